<?xml version="1.0"?>
<!--
  The skytrack dialect: the single source of truth for every message skytrack puts on the wire.
  protocol/generator/mavgen_cpp.py turns it (and its includes) into the C++ messages at build time.

  Id block 60200..60299: above every range all.xml allocates (the last is AVSSUAS 60050..60099) and
  clear of the 600xx ids node-mavlink's bundled dialects already use, so our traffic cannot be
  mistaken for someone else's.

  Designed for the slow, lossy 57600 bit/s pass-through (about 5.7 kB/s with start and stop bits):
  the generator sorts fields into wire order (8-4-2-1 byte elements), so byte arrays and small enums
  sit at the end where MAVLink 2's trailing-zero truncation removes them when they are zero.
  Field names are what `skytrack-mav dump` prints. Pixel coordinates: origin top-left, x right, y down.
-->
<mavlink>
  <include>common_subset.xml</include>
  <version>3</version>
  <dialect>1</dialect>
  <enums>
    <enum name="SKYTRACK_PIXEL_FORMAT">
      <description>Layout of the pixels of an uploaded template (rows top to bottom, no padding).</description>
      <entry value="0" name="SKYTRACK_PIXEL_FORMAT_GREY8">
        <description>One byte per pixel, 0 = black.</description>
      </entry>
      <entry value="1" name="SKYTRACK_PIXEL_FORMAT_BGR8">
        <description>Three bytes per pixel, blue, green, red (OpenCV's order).</description>
      </entry>
    </enum>
    <enum name="SKYTRACK_TEMPLATE_FLAGS" bitmask="true">
      <description>What the payload does with a template once it is complete.</description>
      <entry value="1" name="SKYTRACK_TEMPLATE_FLAGS_START_TRACKING">
        <description>Start tracking with it as soon as it is complete and valid.</description>
      </entry>
      <entry value="2" name="SKYTRACK_TEMPLATE_FLAGS_STORE">
        <description>Store it as the autonomous-mode template (survives restarts).</description>
      </entry>
    </enum>
    <enum name="SKYTRACK_TRANSFER_STATUS">
      <description>State of a chunked template transfer, as reported by its receiver.</description>
      <entry value="0" name="SKYTRACK_TRANSFER_STATUS_IN_PROGRESS">
        <description>Chunks are missing; the bitmap says which.</description>
      </entry>
      <entry value="1" name="SKYTRACK_TRANSFER_STATUS_COMPLETE">
        <description>All chunks received and the CRC-32 matches.</description>
      </entry>
      <entry value="2" name="SKYTRACK_TRANSFER_STATUS_CRC_MISMATCH">
        <description>All chunks received but the CRC-32 differs; the sender must restart.</description>
      </entry>
      <entry value="3" name="SKYTRACK_TRANSFER_STATUS_REJECTED_SIZE">
        <description>Width, height, byte count or chunk count inconsistent or beyond the receiver's limit.</description>
      </entry>
      <entry value="4" name="SKYTRACK_TRANSFER_STATUS_REJECTED_ZERO_VARIANCE">
        <description>The patch is flat: ZNCC is undefined for it.</description>
      </entry>
      <entry value="5" name="SKYTRACK_TRANSFER_STATUS_REJECTED_FORMAT">
        <description>Unknown pixel format.</description>
      </entry>
      <entry value="6" name="SKYTRACK_TRANSFER_STATUS_REJECTED_BUSY">
        <description>Another transfer is in progress.</description>
      </entry>
      <entry value="7" name="SKYTRACK_TRANSFER_STATUS_ABORTED">
        <description>Given up (timeout, or the other side aborted).</description>
      </entry>
      <entry value="8" name="SKYTRACK_TRANSFER_STATUS_UNKNOWN_TRANSFER">
        <description>A chunk or ack names a transfer id the receiver does not know.</description>
      </entry>
    </enum>
    <enum name="SKYTRACK_SELECTION_STATUS">
      <description>The payload's answer to a SKYTRACK_TRACK_SELECTION.</description>
      <entry value="0" name="SKYTRACK_SELECTION_STATUS_ACCEPTED">
        <description>The patch was cut from the named frame and tracking started.</description>
      </entry>
      <entry value="1" name="SKYTRACK_SELECTION_STATUS_UNKNOWN_FRAME">
        <description>The frame is no longer (or never was) in the payload's buffer.</description>
      </entry>
      <entry value="2" name="SKYTRACK_SELECTION_STATUS_OUT_OF_FRAME">
        <description>The rectangle is not inside the frame, or frame_width/height do not match.</description>
      </entry>
      <entry value="3" name="SKYTRACK_SELECTION_STATUS_TOO_SMALL">
        <description>The rectangle is below the tracker's minimum template size.</description>
      </entry>
      <entry value="4" name="SKYTRACK_SELECTION_STATUS_ZERO_VARIANCE">
        <description>The patch is flat.</description>
      </entry>
      <entry value="5" name="SKYTRACK_SELECTION_STATUS_REJECTED">
        <description>Refused for another reason (mode, busy); a STATUSTEXT may say why.</description>
      </entry>
      <entry value="6" name="SKYTRACK_SELECTION_STATUS_TOO_LARGE">
        <description>The rectangle is above the tracker's maximum template size.</description>
      </entry>
    </enum>
    <enum name="SKYTRACK_TRACKER_STATE">
      <description>The tracker's state machine (see DESIGN.md, "The tracker").</description>
      <entry value="0" name="SKYTRACK_TRACKER_STATE_IDLE"><description>No template.</description></entry>
      <entry value="1" name="SKYTRACK_TRACKER_STATE_ACQUIRING"><description>Template set, not found yet.</description></entry>
      <entry value="2" name="SKYTRACK_TRACKER_STATE_TRACKING"><description>Found in this frame.</description></entry>
      <entry value="3" name="SKYTRACK_TRACKER_STATE_COASTING"><description>Missed; following the Kalman prediction.</description></entry>
      <entry value="4" name="SKYTRACK_TRACKER_STATE_LOST"><description>Missed too long; searching the whole frame.</description></entry>
    </enum>
    <enum name="SKYTRACK_MODE">
      <description>Who drives the gimbal.</description>
      <entry value="0" name="SKYTRACK_MODE_IDLE"><description>Nobody: gimbal holds.</description></entry>
      <entry value="1" name="SKYTRACK_MODE_MANUAL"><description>The operator's joystick rates.</description></entry>
      <entry value="2" name="SKYTRACK_MODE_AUTONOMOUS"><description>The tracker, from a stored template, no ground station needed.</description></entry>
      <entry value="3" name="SKYTRACK_MODE_OPERATOR"><description>The tracker, on a target the operator selected.</description></entry>
    </enum>
    <enum name="SKYTRACK_TEMPLATE_SOURCE">
      <description>Where the tracker's current template came from.</description>
      <entry value="0" name="SKYTRACK_TEMPLATE_SOURCE_NONE"/>
      <entry value="1" name="SKYTRACK_TEMPLATE_SOURCE_SELECTION"><description>Cut from a buffered frame (SKYTRACK_TRACK_SELECTION).</description></entry>
      <entry value="2" name="SKYTRACK_TEMPLATE_SOURCE_UPLOAD"><description>Uploaded (SKYTRACK_TEMPLATE_*).</description></entry>
      <entry value="3" name="SKYTRACK_TEMPLATE_SOURCE_STORED"><description>Loaded from storage at start-up.</description></entry>
      <entry value="4" name="SKYTRACK_TEMPLATE_SOURCE_COMMAND"><description>MAV_CMD_CAMERA_TRACK_RECTANGLE/POINT on the current frame.</description></entry>
    </enum>
    <enum name="SKYTRACK_LINK_ID">
      <description>Which of the payload's links a SKYTRACK_LINK_STATS describes.</description>
      <entry value="0" name="SKYTRACK_LINK_ID_UPLINK"><description>The slow autopilot pass-through.</description></entry>
      <entry value="1" name="SKYTRACK_LINK_ID_DOWNLINK"><description>The fast UDP telemetry link.</description></entry>
    </enum>
  </enums>
  <messages>
    <message id="60200" name="SKYTRACK_TRACK_SELECTION">
      <description>Operator to payload: track what is inside this rectangle of that frame. The payload cuts the
        patch from its own buffered copy of frame_id, so only this message crosses the slow link.
        Answered by SKYTRACK_SELECTION_RESULT; resend with the same request_id until answered.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint16_t" name="request_id">Sender's id for this request, echoed in the result; a repeat with the same id is not applied twice.</field>
      <field type="uint32_t" name="frame_id">Id of the payload frame the operator drew on (SKYTRACK_FRAME_CHUNK.frame_id / SKYTRACK_TRACKER_STATUS.frame_id).</field>
      <field type="uint16_t" name="x" units="pix">Left edge of the rectangle in that frame, in the camera's full-resolution pixels (a ground station showing a sampled-down frame scales up by frame_width / SKYTRACK_FRAME_CHUNK.width).</field>
      <field type="uint16_t" name="y" units="pix">Top edge of the rectangle in that frame, in camera pixels.</field>
      <field type="uint16_t" name="width" units="pix">Rectangle width.</field>
      <field type="uint16_t" name="height" units="pix">Rectangle height.</field>
      <field type="uint16_t" name="frame_width" units="pix">Camera frame width the rectangle refers to (SKYTRACK_TRACKER_STATUS.frame_width); 0 = not checked, any other mismatch is refused (OUT_OF_FRAME).</field>
      <field type="uint16_t" name="frame_height" units="pix">Camera frame height the rectangle refers to; 0 = not checked.</field>
    </message>
    <message id="60201" name="SKYTRACK_SELECTION_RESULT">
      <description>Payload to operator: the answer to a SKYTRACK_TRACK_SELECTION.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint16_t" name="request_id">The request this answers.</field>
      <field type="uint32_t" name="frame_id">The frame the request named.</field>
      <field type="uint8_t" name="result" enum="SKYTRACK_SELECTION_STATUS">Outcome.</field>
    </message>
    <message id="60202" name="SKYTRACK_TEMPLATE_BEGIN">
      <description>Sender to receiver: a template patch follows in chunk_count SKYTRACK_TEMPLATE_CHUNKs.
        Repeated until the receiver's first SKYTRACK_TEMPLATE_ACK for this transfer_id.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint16_t" name="transfer_id">Sender's id for this transfer; a new id supersedes the previous transfer.</field>
      <field type="uint16_t" name="width" units="pix">Patch width.</field>
      <field type="uint16_t" name="height" units="pix">Patch height.</field>
      <field type="uint8_t" name="pixel_format" enum="SKYTRACK_PIXEL_FORMAT">Pixel layout.</field>
      <field type="uint32_t" name="byte_count" units="bytes">Total patch bytes (= width * height * bytes per pixel).</field>
      <field type="uint32_t" name="crc32">CRC-32/ISO-HDLC (zlib's crc32) of all patch bytes.</field>
      <field type="uint8_t" name="chunk_size" units="bytes">Data bytes in every chunk but the last (1..200).</field>
      <field type="uint16_t" name="chunk_count">Number of chunks (= ceil(byte_count / chunk_size)).</field>
      <field type="uint8_t" name="flags" enum="SKYTRACK_TEMPLATE_FLAGS" display="bitmask">What to do with the template once complete.</field>
      <extensions/>
      <field type="uint32_t" name="frame_id">Where the patch was cut, when it was: the payload frame (SKYTRACK_FRAME_CHUNK.frame_id) the ground station cut it from because the payload no longer had it (SKYTRACK_SELECTION_STATUS_UNKNOWN_FRAME). With box_width and box_height 0 the patch has no place and the whole frame is searched.</field>
      <field type="uint16_t" name="box_x" units="pix">Left edge of the patch in that frame, in the camera's full-resolution pixels.</field>
      <field type="uint16_t" name="box_y" units="pix">Top edge of the patch in that frame, in camera pixels.</field>
      <field type="uint16_t" name="box_width" units="pix">Its width in camera pixels; the payload scales the patch (cut from a sampled-down frame) to it.</field>
      <field type="uint16_t" name="box_height" units="pix">Its height in camera pixels.</field>
    </message>
    <message id="60203" name="SKYTRACK_TEMPLATE_CHUNK">
      <description>Sender to receiver: one piece of a template patch.
        200 data bytes: 7 header bytes + 200 = 207-byte payload, 219 B framed (232 B signed), i.e. 91 % (86 %)
        of the slow link carries patch bytes, while one frame holds the link only ~40 ms at 57600 bit/s, so a
        command queued behind a chunk is not delayed more than that; a 64x64 grey patch is 21 chunks.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint16_t" name="transfer_id">The transfer this chunk belongs to.</field>
      <field type="uint16_t" name="chunk_index">0-based; the data is bytes [chunk_index * chunk_size, + data_len) of the patch.</field>
      <field type="uint8_t" name="data_len" units="bytes">Valid bytes in data (the data may itself end in zeros, which truncation cuts).</field>
      <field type="uint8_t[200]" name="data">Patch bytes.</field>
    </message>
    <message id="60204" name="SKYTRACK_TEMPLATE_ACK">
      <description>Receiver to sender: selective-repeat acknowledgement. Sent after a BEGIN, after a burst of chunks
        (or a pause in them), and on completion or rejection; the sender resends only the missing chunks.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint16_t" name="transfer_id">The transfer acknowledged.</field>
      <field type="uint8_t" name="status" enum="SKYTRACK_TRANSFER_STATUS">Transfer state.</field>
      <field type="uint16_t" name="received_count">Distinct chunks received so far.</field>
      <field type="uint16_t" name="base_index">Chunk index of bit 0 of missing (chunks below it are all received).</field>
      <field type="uint8_t[32]" name="missing">Bit i (byte i/8, bit i%8, LSB first) set = chunk base_index + i still missing; covers 256 chunks, trailing zero bytes are cut on the wire.</field>
    </message>
    <message id="60205" name="SKYTRACK_TRACKER_STATUS">
      <description>Payload to ground, ~10 Hz on the fast link: everything the tracker knows about the frame it just
        processed. Box, window and velocities in that frame's pixels. The slow link gets the standard
        CAMERA_TRACKING_IMAGE_STATUS at a low rate instead.</description>
      <field type="uint64_t" name="time_usec" units="us">Capture time of the frame (Unix epoch).</field>
      <field type="uint32_t" name="frame_id">Id of the frame processed.</field>
      <field type="uint8_t" name="state" enum="SKYTRACK_TRACKER_STATE">Tracker state after this frame.</field>
      <field type="float" name="x" units="pix">Target centre x (sub-pixel), NaN if unknown.</field>
      <field type="float" name="y" units="pix">Target centre y (sub-pixel), NaN if unknown.</field>
      <field type="float" name="box_width" units="pix">Target box width.</field>
      <field type="float" name="box_height" units="pix">Target box height.</field>
      <field type="float" name="score">Best ZNCC score in this frame (-1..1), NaN if not searched.</field>
      <field type="float" name="rotation_deg" units="deg">Rotation of the best-matching template copy.</field>
      <field type="float" name="scale">Scale of the best match relative to the template (1 = same size).</field>
      <field type="uint16_t" name="window_x" units="pix">Search window left edge.</field>
      <field type="uint16_t" name="window_y" units="pix">Search window top edge.</field>
      <field type="uint16_t" name="window_width" units="pix">Search window width.</field>
      <field type="uint16_t" name="window_height" units="pix">Search window height.</field>
      <field type="float" name="velocity_x" units="pix/s">Kalman velocity x.</field>
      <field type="float" name="velocity_y" units="pix/s">Kalman velocity y.</field>
      <field type="float" name="sigma_x" units="pix">Kalman position standard deviation x.</field>
      <field type="float" name="sigma_y" units="pix">Kalman position standard deviation y.</field>
      <field type="uint16_t" name="frame_width" units="pix">Frame width.</field>
      <field type="uint16_t" name="frame_height" units="pix">Frame height.</field>
      <field type="float" name="process_ms" units="ms">Tracker time for this frame.</field>
      <field type="float" name="fps" units="Hz">Frames processed per second (smoothed).</field>
      <field type="float" name="latency_ms" units="ms">Capture to status, this frame.</field>
      <field type="uint8_t" name="mode" enum="SKYTRACK_MODE">Who drives the gimbal.</field>
      <field type="uint8_t" name="template_source" enum="SKYTRACK_TEMPLATE_SOURCE">Where the template came from.</field>
    </message>
    <message id="60206" name="SKYTRACK_FRAME_CHUNK">
      <description>Payload to ground over UDP: one piece of a sampled JPEG frame. Every chunk repeats the frame header,
        so reassembly can start from any chunk; the receiver drops frames still incomplete after a timeout.
        230 data bytes fill the 255-byte payload.</description>
      <field type="uint32_t" name="frame_id">Id of the frame (as in SKYTRACK_TRACKER_STATUS and SKYTRACK_TRACK_SELECTION).</field>
      <field type="uint64_t" name="capture_time_usec" units="us">Capture time (Unix epoch).</field>
      <field type="uint32_t" name="byte_count" units="bytes">Size of the whole JPEG.</field>
      <field type="uint16_t" name="chunk_index">0-based; data is bytes [chunk_index * 230, + data_len) of the JPEG.</field>
      <field type="uint16_t" name="chunk_count">Number of chunks of this frame.</field>
      <field type="uint16_t" name="width" units="pix">Image width (as sent; may be scaled from the camera's).</field>
      <field type="uint16_t" name="height" units="pix">Image height (as sent).</field>
      <field type="uint8_t" name="data_len" units="bytes">Valid bytes in data.</field>
      <field type="uint8_t[230]" name="data">JPEG bytes.</field>
    </message>
    <message id="60207" name="SKYTRACK_LINK_STATS">
      <description>Payload to ground, ~1 Hz: the payload's view of one link, so the operator sees loss and rejected
        (e.g. unsigned) traffic on the uplink the ground cannot see. Counters since start, wrapping.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since the payload started.</field>
      <field type="uint8_t" name="link" enum="SKYTRACK_LINK_ID">Which link.</field>
      <field type="uint32_t" name="rx_bytes" units="bytes">Bytes received.</field>
      <field type="uint32_t" name="rx_good">Frames received and accepted.</field>
      <field type="uint32_t" name="rx_lost">Frames missing from sequence gaps.</field>
      <field type="uint32_t" name="rx_bad_crc">Frames with a bad checksum.</field>
      <field type="uint32_t" name="rx_rejected">Frames refused by the signing policy (unsigned, bad signature, replay, too old).</field>
      <field type="uint32_t" name="tx_bytes" units="bytes">Bytes sent.</field>
      <field type="uint32_t" name="tx_dropped">Frames dropped by the rate limiter.</field>
      <field type="uint16_t" name="tx_queue_bytes" units="bytes">Bytes waiting in the rate limiter now.</field>
    </message>
  </messages>
</mavlink>
