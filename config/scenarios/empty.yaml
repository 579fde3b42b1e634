# No aircraft at start: spawn them with the /flight_sim/spawn service.
aircraft: []
