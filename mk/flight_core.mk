# Until the board build exists, `make flight` cross-compiles the portable core only.
_flight: _flight-core
