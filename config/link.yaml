# skytrack-link: the autopilot pass-through between the ground station (A) and the payload (B).
#
#   skytrack-link --config config/link.yaml            # as written here
#   skytrack-link --config config/link.yaml --seed 7   # flags override the file (see --help)
#
# It models what is known of the Piccolo payload pass-through (../shared/reference/mavlink-and-gcs.md
# section 6): an asynchronous serial port at 57,600 bit/s on the aircraft, carried over a shared,
# polled radio datalink of about 40 kbaud. Its packet size, latency and reliability are not published,
# so the figures below are plausible guesses, chosen to be unkind: treat the link as a bursty, lossy
# byte stream. Percentages are per unit: a whole MAVLink frame when the bytes are MAVLink (framing:
# auto), else a whole read or datagram.

a: udpin:127.0.0.1:14600     # ground station side: skytrack-gcs sends here (udp:127.0.0.1:14600)
b: udp:127.0.0.1:14601       # payload side: skytrack-payload listens here (udpin:127.0.0.1:14601)
                             # on the aircraft this would be serial:/dev/ttyUSB0:57600
# seed: 42                   # fixed seed to replay a run; random when absent (always printed)
framing: auto                # auto: split at MAVLink frames where found | raw: per read/datagram
frame_timeout_ms: 250        # a partial frame held this long is passed on as raw bytes
stats_interval_s: 0          # print counters every N s; 0 = only on SIGUSR1 and at exit
return_path: authenticated   # a udpin side answers (and relays) only a sender whose datagram held a frame
                             # that authenticated; others' datagrams are dropped and counted (strangers_dropped)
                             # | any: whoever sent last, everything relayed (for bytes that are not MAVLink)
key_file: ""                 # the ground station's signing key: with it, "authenticated" means verified
                             # (signature and timestamp); without it, only a good MAVLink checksum

link:                        # both directions; a_to_b / b_to_a below override field by field
  rate_bps: 57600            # the payload serial port (0 = unlimited)
  bits_per_byte: 10          # UART 8N1: start + 8 data + stop bits per byte
  latency_ms: 60             # radio + polling + autopilot forwarding, one way
  jitter_ms: 40              # extra delay, uniform in [0, 40] ms; order is kept
  loss:
    random_pct: 2            # independent loss per frame
    burst:                   # Gilbert-Elliott: fades, the other aircraft's poll slot
      good_to_bad_pct: 1     # chance per frame of a burst starting
      bad_to_good_pct: 30    # chance per frame of it ending (mean burst ~3 frames)
      loss_in_bad_pct: 90
      loss_in_good_pct: 0
  duplicate_pct: 0.5         # a retransmitting radio sometimes delivers twice
  reorder_pct: 0.5           # a frame overtaken by the next one
  reorder_max_hold_ms: 200
  corrupt_pct: 0.2           # one byte changed; the MAVLink CRC must catch it
  outages: []                # e.g. [{start_s: 30, end_s: 35}]: link down, everything lost
  mtu_bytes: 0               # most bytes per write out (0 = one frame per write)
  poll_interval_ms: 50       # the ground station polls each aircraft: bytes come in 20 Hz bursts
  queue_limit_bytes: 16384   # ~2.8 s of backlog at 57600 bit/s; beyond that frames are dropped

a_to_b:                      # uplink (commands, setpoints, template chunks)
  outages:
    - {start_s: 120, end_s: 125}   # a 5 s dropout two minutes in

b_to_a: {}                   # downlink status: as `link`
