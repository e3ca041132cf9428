"""Flight control of the tandem tilt-wing: pilot command filters, reference models, hybrid NDI, OSQP control allocation; the command_filter and controller nodes and the in-process runner."""
