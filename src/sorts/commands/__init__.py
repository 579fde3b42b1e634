"""The sub-commands of the `sorts` command line, one module per group (see sorts.cli)."""
