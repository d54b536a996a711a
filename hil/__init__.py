"""python-can / cantools tools for the CAN link to the torquer control unit (TCU)."""
