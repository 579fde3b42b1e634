"""The sub-commands of the `sorts` command line, one module per group (see sorts.cli).

Imports: any part of the package, inside the command that needs it (so that
`sorts --help` stays fast); nothing but ``sorts.cli`` imports it.
"""
