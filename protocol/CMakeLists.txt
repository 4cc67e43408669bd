# skytrack::protocol — MAVLink 2 wire format, the skytrack dialect, signing, chunked transfers, tlog.
# (Filled in by the protocol work; see ../shared/DESIGN.md "The protocol".)
