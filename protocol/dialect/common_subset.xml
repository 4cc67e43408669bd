<?xml version="1.0"?>
<!--
  The standard MAVLink messages and enums skytrack uses, copied field for field (names, types, order,
  extensions) from mavlink/mavlink message_definitions/v1.0/minimal.xml and common.xml (see
  ../shared/reference/mavlink-and-gcs.md, section 2, for the source commit and the CRC_EXTRA values the
  unit test checks them against). Descriptions are shortened; enums hold only the entries we use.
  Do not edit a standard message here without checking it against upstream: CRC_EXTRA depends on
  every non-extension field's type, name and order.
-->
<mavlink>
  <version>3</version>
  <dialect>0</dialect>
  <enums>
    <enum name="MAV_AUTOPILOT">
      <description>Autopilot classes; components that are not autopilots report INVALID.</description>
      <entry value="0" name="MAV_AUTOPILOT_GENERIC"/>
      <entry value="3" name="MAV_AUTOPILOT_ARDUPILOTMEGA"/>
      <entry value="8" name="MAV_AUTOPILOT_INVALID"/>
      <entry value="12" name="MAV_AUTOPILOT_PX4"/>
    </enum>
    <enum name="MAV_TYPE">
      <description>Component type reported in HEARTBEAT.</description>
      <entry value="0" name="MAV_TYPE_GENERIC"/>
      <entry value="1" name="MAV_TYPE_FIXED_WING"/>
      <entry value="2" name="MAV_TYPE_QUADROTOR"/>
      <entry value="6" name="MAV_TYPE_GCS"/>
      <entry value="18" name="MAV_TYPE_ONBOARD_CONTROLLER"/>
      <entry value="26" name="MAV_TYPE_GIMBAL"/>
      <entry value="30" name="MAV_TYPE_CAMERA"/>
    </enum>
    <enum name="MAV_MODE_FLAG" bitmask="true">
      <entry value="128" name="MAV_MODE_FLAG_SAFETY_ARMED"/>
      <entry value="64" name="MAV_MODE_FLAG_MANUAL_INPUT_ENABLED"/>
      <entry value="32" name="MAV_MODE_FLAG_HIL_ENABLED"/>
      <entry value="16" name="MAV_MODE_FLAG_STABILIZE_ENABLED"/>
      <entry value="8" name="MAV_MODE_FLAG_GUIDED_ENABLED"/>
      <entry value="4" name="MAV_MODE_FLAG_AUTO_ENABLED"/>
      <entry value="2" name="MAV_MODE_FLAG_TEST_ENABLED"/>
      <entry value="1" name="MAV_MODE_FLAG_CUSTOM_MODE_ENABLED"/>
    </enum>
    <enum name="MAV_STATE">
      <entry value="0" name="MAV_STATE_UNINIT"/>
      <entry value="1" name="MAV_STATE_BOOT"/>
      <entry value="2" name="MAV_STATE_CALIBRATING"/>
      <entry value="3" name="MAV_STATE_STANDBY"/>
      <entry value="4" name="MAV_STATE_ACTIVE"/>
      <entry value="5" name="MAV_STATE_CRITICAL"/>
      <entry value="6" name="MAV_STATE_EMERGENCY"/>
      <entry value="7" name="MAV_STATE_POWEROFF"/>
      <entry value="8" name="MAV_STATE_FLIGHT_TERMINATION"/>
    </enum>
    <enum name="MAV_COMPONENT">
      <entry value="0" name="MAV_COMP_ID_ALL"/>
      <entry value="1" name="MAV_COMP_ID_AUTOPILOT1"/>
      <entry value="100" name="MAV_COMP_ID_CAMERA"/>
      <entry value="154" name="MAV_COMP_ID_GIMBAL"/>
      <entry value="190" name="MAV_COMP_ID_MISSIONPLANNER"/>
      <entry value="191" name="MAV_COMP_ID_ONBOARD_COMPUTER"/>
    </enum>
    <enum name="MAV_CMD">
      <description>The commands skytrack sends or answers (COMMAND_LONG / COMMAND_INT command field).</description>
      <entry value="195" name="MAV_CMD_DO_SET_ROI_LOCATION"/>
      <entry value="197" name="MAV_CMD_DO_SET_ROI_NONE"/>
      <entry value="246" name="MAV_CMD_PREFLIGHT_REBOOT_SHUTDOWN"/>
      <entry value="511" name="MAV_CMD_SET_MESSAGE_INTERVAL"/>
      <entry value="512" name="MAV_CMD_REQUEST_MESSAGE"/>
      <entry value="531" name="MAV_CMD_SET_CAMERA_ZOOM"/>
      <entry value="1000" name="MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW"/>
      <entry value="1001" name="MAV_CMD_DO_GIMBAL_MANAGER_CONFIGURE"/>
      <entry value="2004" name="MAV_CMD_CAMERA_TRACK_POINT"/>
      <entry value="2005" name="MAV_CMD_CAMERA_TRACK_RECTANGLE"/>
      <entry value="2010" name="MAV_CMD_CAMERA_STOP_TRACKING"/>
      <entry value="31010" name="MAV_CMD_USER_1"/>
      <entry value="31011" name="MAV_CMD_USER_2"/>
      <entry value="31012" name="MAV_CMD_USER_3"/>
      <entry value="31013" name="MAV_CMD_USER_4"/>
      <entry value="31014" name="MAV_CMD_USER_5"/>
    </enum>
    <enum name="MAV_RESULT">
      <entry value="0" name="MAV_RESULT_ACCEPTED"/>
      <entry value="1" name="MAV_RESULT_TEMPORARILY_REJECTED"/>
      <entry value="2" name="MAV_RESULT_DENIED"/>
      <entry value="3" name="MAV_RESULT_UNSUPPORTED"/>
      <entry value="4" name="MAV_RESULT_FAILED"/>
      <entry value="5" name="MAV_RESULT_IN_PROGRESS"/>
      <entry value="6" name="MAV_RESULT_CANCELLED"/>
      <entry value="7" name="MAV_RESULT_COMMAND_LONG_ONLY"/>
      <entry value="8" name="MAV_RESULT_COMMAND_INT_ONLY"/>
      <entry value="9" name="MAV_RESULT_COMMAND_UNSUPPORTED_MAV_FRAME"/>
      <entry value="10" name="MAV_RESULT_NOT_IN_CONTROL"/>
    </enum>
    <enum name="MAV_SEVERITY">
      <entry value="0" name="MAV_SEVERITY_EMERGENCY"/>
      <entry value="1" name="MAV_SEVERITY_ALERT"/>
      <entry value="2" name="MAV_SEVERITY_CRITICAL"/>
      <entry value="3" name="MAV_SEVERITY_ERROR"/>
      <entry value="4" name="MAV_SEVERITY_WARNING"/>
      <entry value="5" name="MAV_SEVERITY_NOTICE"/>
      <entry value="6" name="MAV_SEVERITY_INFO"/>
      <entry value="7" name="MAV_SEVERITY_DEBUG"/>
    </enum>
    <enum name="MAV_PARAM_TYPE">
      <entry value="1" name="MAV_PARAM_TYPE_UINT8"/>
      <entry value="2" name="MAV_PARAM_TYPE_INT8"/>
      <entry value="3" name="MAV_PARAM_TYPE_UINT16"/>
      <entry value="4" name="MAV_PARAM_TYPE_INT16"/>
      <entry value="5" name="MAV_PARAM_TYPE_UINT32"/>
      <entry value="6" name="MAV_PARAM_TYPE_INT32"/>
      <entry value="7" name="MAV_PARAM_TYPE_UINT64"/>
      <entry value="8" name="MAV_PARAM_TYPE_INT64"/>
      <entry value="9" name="MAV_PARAM_TYPE_REAL32"/>
      <entry value="10" name="MAV_PARAM_TYPE_REAL64"/>
    </enum>
    <enum name="MAV_FRAME">
      <entry value="0" name="MAV_FRAME_GLOBAL"/>
      <entry value="1" name="MAV_FRAME_LOCAL_NED"/>
      <entry value="2" name="MAV_FRAME_MISSION"/>
      <entry value="3" name="MAV_FRAME_GLOBAL_RELATIVE_ALT"/>
      <entry value="12" name="MAV_FRAME_BODY_FRD"/>
    </enum>
    <enum name="GIMBAL_MANAGER_FLAGS" bitmask="true">
      <description>Flags for high level gimbal manager operation; the low 16 bits equal GIMBAL_DEVICE_FLAGS.</description>
      <entry value="1" name="GIMBAL_MANAGER_FLAGS_RETRACT"/>
      <entry value="2" name="GIMBAL_MANAGER_FLAGS_NEUTRAL"/>
      <entry value="4" name="GIMBAL_MANAGER_FLAGS_ROLL_LOCK"/>
      <entry value="8" name="GIMBAL_MANAGER_FLAGS_PITCH_LOCK"/>
      <entry value="16" name="GIMBAL_MANAGER_FLAGS_YAW_LOCK"/>
      <entry value="32" name="GIMBAL_MANAGER_FLAGS_YAW_IN_VEHICLE_FRAME"/>
      <entry value="64" name="GIMBAL_MANAGER_FLAGS_YAW_IN_EARTH_FRAME"/>
      <entry value="128" name="GIMBAL_MANAGER_FLAGS_ACCEPTS_YAW_IN_EARTH_FRAME"/>
      <entry value="256" name="GIMBAL_MANAGER_FLAGS_RC_EXCLUSIVE"/>
      <entry value="512" name="GIMBAL_MANAGER_FLAGS_RC_MIXED"/>
    </enum>
    <enum name="GIMBAL_DEVICE_FLAGS" bitmask="true">
      <entry value="1" name="GIMBAL_DEVICE_FLAGS_RETRACT"/>
      <entry value="2" name="GIMBAL_DEVICE_FLAGS_NEUTRAL"/>
      <entry value="4" name="GIMBAL_DEVICE_FLAGS_ROLL_LOCK"/>
      <entry value="8" name="GIMBAL_DEVICE_FLAGS_PITCH_LOCK"/>
      <entry value="16" name="GIMBAL_DEVICE_FLAGS_YAW_LOCK"/>
      <entry value="32" name="GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME"/>
      <entry value="64" name="GIMBAL_DEVICE_FLAGS_YAW_IN_EARTH_FRAME"/>
      <entry value="128" name="GIMBAL_DEVICE_FLAGS_ACCEPTS_YAW_IN_EARTH_FRAME"/>
      <entry value="256" name="GIMBAL_DEVICE_FLAGS_RC_EXCLUSIVE"/>
      <entry value="512" name="GIMBAL_DEVICE_FLAGS_RC_MIXED"/>
    </enum>
    <enum name="GIMBAL_DEVICE_CAP_FLAGS" bitmask="true">
      <entry value="1" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_RETRACT"/>
      <entry value="2" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_NEUTRAL"/>
      <entry value="4" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_ROLL_AXIS"/>
      <entry value="8" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_ROLL_FOLLOW"/>
      <entry value="16" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_ROLL_LOCK"/>
      <entry value="32" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_PITCH_AXIS"/>
      <entry value="64" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_PITCH_FOLLOW"/>
      <entry value="128" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_PITCH_LOCK"/>
      <entry value="256" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_YAW_AXIS"/>
      <entry value="512" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_YAW_FOLLOW"/>
      <entry value="1024" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_YAW_LOCK"/>
      <entry value="2048" name="GIMBAL_DEVICE_CAP_FLAGS_SUPPORTS_INFINITE_YAW"/>
      <entry value="4096" name="GIMBAL_DEVICE_CAP_FLAGS_SUPPORTS_YAW_IN_EARTH_FRAME"/>
      <entry value="8192" name="GIMBAL_DEVICE_CAP_FLAGS_HAS_RC_INPUTS"/>
    </enum>
    <enum name="GIMBAL_MANAGER_CAP_FLAGS" bitmask="true">
      <entry value="1" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_RETRACT"/>
      <entry value="2" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_NEUTRAL"/>
      <entry value="4" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_ROLL_AXIS"/>
      <entry value="8" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_ROLL_FOLLOW"/>
      <entry value="16" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_ROLL_LOCK"/>
      <entry value="32" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_PITCH_AXIS"/>
      <entry value="64" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_PITCH_FOLLOW"/>
      <entry value="128" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_PITCH_LOCK"/>
      <entry value="256" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_YAW_AXIS"/>
      <entry value="512" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_YAW_FOLLOW"/>
      <entry value="1024" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_YAW_LOCK"/>
      <entry value="2048" name="GIMBAL_MANAGER_CAP_FLAGS_SUPPORTS_INFINITE_YAW"/>
      <entry value="4096" name="GIMBAL_MANAGER_CAP_FLAGS_SUPPORTS_YAW_IN_EARTH_FRAME"/>
      <entry value="8192" name="GIMBAL_MANAGER_CAP_FLAGS_HAS_RC_INPUTS"/>
      <entry value="65536" name="GIMBAL_MANAGER_CAP_FLAGS_CAN_POINT_LOCATION_LOCAL"/>
      <entry value="131072" name="GIMBAL_MANAGER_CAP_FLAGS_CAN_POINT_LOCATION_GLOBAL"/>
    </enum>
    <enum name="GIMBAL_DEVICE_ERROR_FLAGS" bitmask="true">
      <entry value="1" name="GIMBAL_DEVICE_ERROR_FLAGS_AT_ROLL_LIMIT"/>
      <entry value="2" name="GIMBAL_DEVICE_ERROR_FLAGS_AT_PITCH_LIMIT"/>
      <entry value="4" name="GIMBAL_DEVICE_ERROR_FLAGS_AT_YAW_LIMIT"/>
      <entry value="8" name="GIMBAL_DEVICE_ERROR_FLAGS_ENCODER_ERROR"/>
      <entry value="16" name="GIMBAL_DEVICE_ERROR_FLAGS_POWER_ERROR"/>
      <entry value="32" name="GIMBAL_DEVICE_ERROR_FLAGS_MOTOR_ERROR"/>
      <entry value="64" name="GIMBAL_DEVICE_ERROR_FLAGS_SOFTWARE_ERROR"/>
      <entry value="128" name="GIMBAL_DEVICE_ERROR_FLAGS_COMMS_ERROR"/>
      <entry value="256" name="GIMBAL_DEVICE_ERROR_FLAGS_CALIBRATION_RUNNING"/>
      <entry value="512" name="GIMBAL_DEVICE_ERROR_FLAGS_NO_MANAGER"/>
    </enum>
    <enum name="CAMERA_CAP_FLAGS" bitmask="true">
      <entry value="1" name="CAMERA_CAP_FLAGS_CAPTURE_VIDEO"/>
      <entry value="2" name="CAMERA_CAP_FLAGS_CAPTURE_IMAGE"/>
      <entry value="4" name="CAMERA_CAP_FLAGS_HAS_MODES"/>
      <entry value="8" name="CAMERA_CAP_FLAGS_CAN_CAPTURE_IMAGE_IN_VIDEO_MODE"/>
      <entry value="16" name="CAMERA_CAP_FLAGS_CAN_CAPTURE_VIDEO_IN_IMAGE_MODE"/>
      <entry value="32" name="CAMERA_CAP_FLAGS_HAS_IMAGE_SURVEY_MODE"/>
      <entry value="64" name="CAMERA_CAP_FLAGS_HAS_BASIC_ZOOM"/>
      <entry value="128" name="CAMERA_CAP_FLAGS_HAS_BASIC_FOCUS"/>
      <entry value="256" name="CAMERA_CAP_FLAGS_HAS_VIDEO_STREAM"/>
      <entry value="512" name="CAMERA_CAP_FLAGS_HAS_TRACKING_POINT"/>
      <entry value="1024" name="CAMERA_CAP_FLAGS_HAS_TRACKING_RECTANGLE"/>
      <entry value="2048" name="CAMERA_CAP_FLAGS_HAS_TRACKING_GEO_STATUS"/>
    </enum>
    <enum name="CAMERA_TRACKING_STATUS_FLAGS">
      <entry value="0" name="CAMERA_TRACKING_STATUS_FLAGS_IDLE"/>
      <entry value="1" name="CAMERA_TRACKING_STATUS_FLAGS_ACTIVE"/>
      <entry value="2" name="CAMERA_TRACKING_STATUS_FLAGS_ERROR"/>
      <entry value="4" name="CAMERA_TRACKING_STATUS_FLAGS_MTI"/>
      <entry value="8" name="CAMERA_TRACKING_STATUS_FLAGS_COASTING"/>
    </enum>
    <enum name="CAMERA_TRACKING_MODE">
      <entry value="0" name="CAMERA_TRACKING_MODE_NONE"/>
      <entry value="1" name="CAMERA_TRACKING_MODE_POINT"/>
      <entry value="2" name="CAMERA_TRACKING_MODE_RECTANGLE"/>
    </enum>
    <enum name="CAMERA_TRACKING_TARGET_DATA" bitmask="true">
      <entry value="0" name="CAMERA_TRACKING_TARGET_DATA_NONE"/>
      <entry value="1" name="CAMERA_TRACKING_TARGET_DATA_EMBEDDED"/>
      <entry value="2" name="CAMERA_TRACKING_TARGET_DATA_RENDERED"/>
      <entry value="4" name="CAMERA_TRACKING_TARGET_DATA_IN_STATUS"/>
    </enum>
    <enum name="MAVLINK_DATA_STREAM_TYPE">
      <entry value="0" name="MAVLINK_DATA_STREAM_IMG_JPEG"/>
      <entry value="1" name="MAVLINK_DATA_STREAM_IMG_BMP"/>
      <entry value="2" name="MAVLINK_DATA_STREAM_IMG_RAW8U"/>
      <entry value="3" name="MAVLINK_DATA_STREAM_IMG_RAW32U"/>
      <entry value="4" name="MAVLINK_DATA_STREAM_IMG_PGM"/>
      <entry value="5" name="MAVLINK_DATA_STREAM_IMG_PNG"/>
    </enum>
    <enum name="VIDEO_STREAM_TYPE">
      <description>Video stream types (common.xml).</description>
      <entry value="0" name="VIDEO_STREAM_TYPE_RTSP"><description>Stream is RTSP</description></entry>
      <entry value="1" name="VIDEO_STREAM_TYPE_RTPUDP"><description>Stream is RTP UDP (URI gives the port number)</description></entry>
      <entry value="2" name="VIDEO_STREAM_TYPE_TCP_MPEG"><description>Stream is MPEG on TCP</description></entry>
      <entry value="3" name="VIDEO_STREAM_TYPE_MPEG_TS"><description>Stream is MPEG TS (URI gives the port number)</description></entry>
    </enum>
    <enum name="VIDEO_STREAM_STATUS_FLAGS" bitmask="true">
      <description>Stream status flags (common.xml).</description>
      <entry value="1" name="VIDEO_STREAM_STATUS_FLAGS_RUNNING"><description>Stream is active (running)</description></entry>
      <entry value="2" name="VIDEO_STREAM_STATUS_FLAGS_THERMAL"><description>Stream is thermal imaging</description></entry>
      <entry value="4" name="VIDEO_STREAM_STATUS_FLAGS_THERMAL_RANGE_ENABLED"><description>Stream can report thermal range</description></entry>
    </enum>
    <enum name="VIDEO_STREAM_ENCODING">
      <description>Video stream encodings (common.xml).</description>
      <entry value="0" name="VIDEO_STREAM_ENCODING_UNKNOWN"><description>Stream encoding is unknown</description></entry>
      <entry value="1" name="VIDEO_STREAM_ENCODING_H264"><description>Stream encoding is H.264</description></entry>
      <entry value="2" name="VIDEO_STREAM_ENCODING_H265"><description>Stream encoding is H.265</description></entry>
    </enum>
  </enums>
  <messages>
    <message id="0" name="HEARTBEAT">
      <description>The heartbeat shows that a system or component is present and responding (minimal.xml).</description>
      <field type="uint8_t" name="type" enum="MAV_TYPE">Vehicle or component type.</field>
      <field type="uint8_t" name="autopilot" enum="MAV_AUTOPILOT">Autopilot type / class; INVALID for non-flight controllers.</field>
      <field type="uint8_t" name="base_mode" enum="MAV_MODE_FLAG" display="bitmask">System mode bitmap.</field>
      <field type="uint32_t" name="custom_mode">A bitfield for use for autopilot-specific flags.</field>
      <field type="uint8_t" name="system_status" enum="MAV_STATE">System status flag.</field>
      <field type="uint8_t_mavlink_version" name="mavlink_version">MAVLink version, not writable by user, gets added by protocol because of magic data type: uint8_t_mavlink_version</field>
    </message>
    <message id="2" name="SYSTEM_TIME">
      <field type="uint64_t" name="time_unix_usec" units="us">Timestamp (UNIX epoch time).</field>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
    </message>
    <message id="4" name="PING">
      <field type="uint64_t" name="time_usec" units="us">Timestamp (UNIX Epoch time or time since system boot).</field>
      <field type="uint32_t" name="seq">PING sequence</field>
      <field type="uint8_t" name="target_system">0: request ping from all receiving systems.</field>
      <field type="uint8_t" name="target_component">0: request ping from all receiving components.</field>
    </message>
    <message id="20" name="PARAM_REQUEST_READ">
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="char[16]" name="param_id">Onboard parameter id, NUL-terminated unless 16 chars long.</field>
      <field type="int16_t" name="param_index" invalid="-1">Parameter index. Send -1 to use the param ID field as identifier.</field>
    </message>
    <message id="21" name="PARAM_REQUEST_LIST">
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
    </message>
    <message id="22" name="PARAM_VALUE">
      <field type="char[16]" name="param_id">Onboard parameter id, NUL-terminated unless 16 chars long.</field>
      <field type="float" name="param_value">Onboard parameter value</field>
      <field type="uint8_t" name="param_type" enum="MAV_PARAM_TYPE">Onboard parameter type.</field>
      <field type="uint16_t" name="param_count">Total number of onboard parameters</field>
      <field type="uint16_t" name="param_index">Index of this onboard parameter</field>
    </message>
    <message id="23" name="PARAM_SET">
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="char[16]" name="param_id">Onboard parameter id, NUL-terminated unless 16 chars long.</field>
      <field type="float" name="param_value">Onboard parameter value</field>
      <field type="uint8_t" name="param_type" enum="MAV_PARAM_TYPE">Onboard parameter type.</field>
    </message>
    <message id="69" name="MANUAL_CONTROL">
      <field type="uint8_t" name="target">The system to be controlled.</field>
      <field type="int16_t" name="x" invalid="INT16_MAX">X-axis, normalized to [-1000,1000].</field>
      <field type="int16_t" name="y" invalid="INT16_MAX">Y-axis, normalized to [-1000,1000].</field>
      <field type="int16_t" name="z" invalid="INT16_MAX">Z-axis, normalized to [-1000,1000].</field>
      <field type="int16_t" name="r" invalid="INT16_MAX">R-axis, normalized to [-1000,1000].</field>
      <field type="uint16_t" name="buttons">Buttons 1..16, bit 0 = button 1.</field>
      <extensions/>
      <field type="uint16_t" name="buttons2">Buttons 17..32.</field>
      <field type="uint8_t" name="enabled_extensions">Bit 0: pitch (s), bit 1: roll (t), bits 2-7: aux1..aux6.</field>
      <field type="int16_t" name="s">Pitch-only axis, normalized to [-1000,1000].</field>
      <field type="int16_t" name="t">Roll-only axis, normalized to [-1000,1000].</field>
      <field type="int16_t" name="aux1">Aux continuous input field 1.</field>
      <field type="int16_t" name="aux2">Aux continuous input field 2.</field>
      <field type="int16_t" name="aux3">Aux continuous input field 3.</field>
      <field type="int16_t" name="aux4">Aux continuous input field 4.</field>
      <field type="int16_t" name="aux5">Aux continuous input field 5.</field>
      <field type="int16_t" name="aux6">Aux continuous input field 6.</field>
    </message>
    <message id="75" name="COMMAND_INT">
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint8_t" name="frame" enum="MAV_FRAME">The coordinate system of the COMMAND.</field>
      <field type="uint16_t" name="command" enum="MAV_CMD">The scheduled action for the mission item.</field>
      <field type="uint8_t" name="current">Not used.</field>
      <field type="uint8_t" name="autocontinue">Not used (set 0).</field>
      <field type="float" name="param1">PARAM1, see MAV_CMD enum</field>
      <field type="float" name="param2">PARAM2, see MAV_CMD enum</field>
      <field type="float" name="param3">PARAM3, see MAV_CMD enum</field>
      <field type="float" name="param4">PARAM4, see MAV_CMD enum</field>
      <field type="int32_t" name="x">PARAM5 / local: x position in meters * 1e4, global: latitude in degrees * 10^7</field>
      <field type="int32_t" name="y">PARAM6 / local: y position in meters * 1e4, global: longitude in degrees * 10^7</field>
      <field type="float" name="z">PARAM7 / z position: global: altitude in meters.</field>
    </message>
    <message id="76" name="COMMAND_LONG">
      <field type="uint8_t" name="target_system">System which should execute the command</field>
      <field type="uint8_t" name="target_component">Component which should execute the command, 0 for all components</field>
      <field type="uint16_t" name="command" enum="MAV_CMD">Command ID (of command to send).</field>
      <field type="uint8_t" name="confirmation">0: First transmission of this command. 1-255: Confirmation transmissions.</field>
      <field type="float" name="param1">Parameter 1 (for the specific command).</field>
      <field type="float" name="param2">Parameter 2 (for the specific command).</field>
      <field type="float" name="param3">Parameter 3 (for the specific command).</field>
      <field type="float" name="param4">Parameter 4 (for the specific command).</field>
      <field type="float" name="param5">Parameter 5 (for the specific command).</field>
      <field type="float" name="param6">Parameter 6 (for the specific command).</field>
      <field type="float" name="param7">Parameter 7 (for the specific command).</field>
    </message>
    <message id="77" name="COMMAND_ACK">
      <field type="uint16_t" name="command" enum="MAV_CMD">Command ID (of acknowledged command).</field>
      <field type="uint8_t" name="result" enum="MAV_RESULT">Result of command.</field>
      <extensions/>
      <field type="uint8_t" name="progress" units="%" invalid="UINT8_MAX">Progress percentage when result is MAV_RESULT_IN_PROGRESS.</field>
      <field type="int32_t" name="result_param2">Additional result information.</field>
      <field type="uint8_t" name="target_system">System ID of the target recipient.</field>
      <field type="uint8_t" name="target_component">Component ID of the target recipient.</field>
    </message>
    <message id="111" name="TIMESYNC">
      <field type="int64_t" name="tc1" units="ns">Time sync timestamp 1. 0 in a request.</field>
      <field type="int64_t" name="ts1" units="ns">Time sync timestamp 2. Timestamp of the request sender.</field>
      <extensions/>
      <field type="uint8_t" name="target_system">Target sysid for a response; 0 in a request (broadcast).</field>
      <field type="uint8_t" name="target_component">Target compid for a response; 0 in a request (broadcast).</field>
    </message>
    <message id="130" name="DATA_TRANSMISSION_HANDSHAKE">
      <field type="uint8_t" name="type" enum="MAVLINK_DATA_STREAM_TYPE">Type of requested/acknowledged data.</field>
      <field type="uint32_t" name="size" units="bytes">total data size (set on ACK only).</field>
      <field type="uint16_t" name="width">Width of a matrix or image.</field>
      <field type="uint16_t" name="height">Height of a matrix or image.</field>
      <field type="uint16_t" name="packets">Number of packets being sent (set on ACK only).</field>
      <field type="uint8_t" name="payload" units="bytes">Payload size per packet (normally 253 byte).</field>
      <field type="uint8_t" name="jpg_quality" units="%">JPEG quality. Values: [1-100].</field>
    </message>
    <message id="131" name="ENCAPSULATED_DATA">
      <field type="uint16_t" name="seqnr">sequence number (starting with 0 on every transmission)</field>
      <field type="uint8_t[253]" name="data">image data bytes</field>
    </message>
    <message id="253" name="STATUSTEXT">
      <field type="uint8_t" name="severity" enum="MAV_SEVERITY">Severity of status. Relies on the definitions within RFC-5424.</field>
      <field type="char[50]" name="text">Status text message, without null termination character</field>
      <extensions/>
      <field type="uint16_t" name="id">Unique (opaque) identifier for this statustext message; 0 = single chunk.</field>
      <field type="uint8_t" name="chunk_seq">This chunk's sequence number; indexing is from zero.</field>
    </message>
    <message id="259" name="CAMERA_INFORMATION">
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="uint8_t[32]" name="vendor_name">Name of the camera vendor</field>
      <field type="uint8_t[32]" name="model_name">Name of the camera model</field>
      <field type="uint32_t" name="firmware_version">Version of the camera firmware, encoded as (Dev &amp; 0xff) &lt;&lt; 24 | (Patch &amp; 0xff) &lt;&lt; 16 | (Minor &amp; 0xff) &lt;&lt; 8 | (Major &amp; 0xff).</field>
      <field type="float" name="focal_length" units="mm" invalid="NaN">Focal length.</field>
      <field type="float" name="sensor_size_h" units="mm" invalid="NaN">Image sensor size horizontal.</field>
      <field type="float" name="sensor_size_v" units="mm" invalid="NaN">Image sensor size vertical.</field>
      <field type="uint16_t" name="resolution_h" units="pix" invalid="0">Horizontal image resolution.</field>
      <field type="uint16_t" name="resolution_v" units="pix" invalid="0">Vertical image resolution.</field>
      <field type="uint8_t" name="lens_id" invalid="0">Reserved for a lens ID.</field>
      <field type="uint32_t" name="flags" enum="CAMERA_CAP_FLAGS" display="bitmask">Bitmap of camera capability flags.</field>
      <field type="uint16_t" name="cam_definition_version">Camera definition version (iteration).</field>
      <field type="char[140]" name="cam_definition_uri">Camera definition URI (if any, otherwise only basic functions will be available).</field>
      <extensions/>
      <field type="uint8_t" name="gimbal_device_id" invalid="0">Gimbal id of a gimbal associated with this camera.</field>
      <field type="uint8_t" name="camera_device_id" invalid="0">Camera id of a non-MAVLink camera attached to an autopilot (1-6); 0 if the component is a MAVLink camera.</field>
    </message>
    <message id="269" name="VIDEO_STREAM_INFORMATION">
      <description>Information about video stream. It may be requested using MAV_CMD_REQUEST_MESSAGE, where param2 indicates the video stream id: 0 for all streams, 1 for first, 2 for second, etc.</description>
      <field type="uint8_t" name="stream_id" instance="true">Video Stream ID (1 for first, 2 for second, etc.)</field>
      <field type="uint8_t" name="count">Number of streams available.</field>
      <field type="uint8_t" name="type" enum="VIDEO_STREAM_TYPE">Type of stream.</field>
      <field type="uint16_t" name="flags" enum="VIDEO_STREAM_STATUS_FLAGS" display="bitmask">Bitmap of stream status flags.</field>
      <field type="float" name="framerate" units="Hz">Frame rate.</field>
      <field type="uint16_t" name="resolution_h" units="pix">Horizontal resolution.</field>
      <field type="uint16_t" name="resolution_v" units="pix">Vertical resolution.</field>
      <field type="uint32_t" name="bitrate" units="bits/s">Bit rate.</field>
      <field type="uint16_t" name="rotation" units="deg">Video image rotation clockwise.</field>
      <field type="uint16_t" name="hfov" units="deg">Horizontal Field of view.</field>
      <field type="char[32]" name="name">Stream name.</field>
      <field type="char[160]" name="uri">Video stream URI (TCP or RTSP URI ground station should connect to) or port number (UDP port ground station should listen to).</field>
      <extensions/>
      <field type="uint8_t" name="encoding" enum="VIDEO_STREAM_ENCODING">Encoding of stream.</field>
      <field type="uint8_t" name="camera_device_id" default="0" minValue="0" maxValue="6">Camera id of a non-MAVLink camera attached to an autopilot (1-6). 0 if the component is a MAVLink camera (with its own component id).</field>
    </message>
    <message id="270" name="VIDEO_STREAM_STATUS">
      <description>Information about the status of a video stream. It may be requested using MAV_CMD_REQUEST_MESSAGE.</description>
      <field type="uint8_t" name="stream_id" instance="true">Video Stream ID (1 for first, 2 for second, etc.)</field>
      <field type="uint16_t" name="flags" enum="VIDEO_STREAM_STATUS_FLAGS" display="bitmask">Bitmap of stream status flags</field>
      <field type="float" name="framerate" units="Hz">Frame rate</field>
      <field type="uint16_t" name="resolution_h" units="pix">Horizontal resolution</field>
      <field type="uint16_t" name="resolution_v" units="pix">Vertical resolution</field>
      <field type="uint32_t" name="bitrate" units="bits/s">Bit rate</field>
      <field type="uint16_t" name="rotation" units="deg">Video image rotation clockwise</field>
      <field type="uint16_t" name="hfov" units="deg">Horizontal Field of view</field>
      <extensions/>
      <field type="uint8_t" name="camera_device_id" default="0" minValue="0" maxValue="6">Camera id of a non-MAVLink camera attached to an autopilot (1-6). 0 if the component is a MAVLink camera (with its own component id).</field>
    </message>
    <message id="275" name="CAMERA_TRACKING_IMAGE_STATUS">
      <field type="uint8_t" name="tracking_status" enum="CAMERA_TRACKING_STATUS_FLAGS">Current tracking status</field>
      <field type="uint8_t" name="tracking_mode" enum="CAMERA_TRACKING_MODE">Current tracking mode</field>
      <field type="uint8_t" name="target_data" enum="CAMERA_TRACKING_TARGET_DATA" display="bitmask">Defines location of target data</field>
      <field type="float" name="point_x" invalid="NaN">Current tracked point x value if CAMERA_TRACKING_MODE_POINT (normalized 0..1, 0 is left, 1 is right).</field>
      <field type="float" name="point_y" invalid="NaN">Current tracked point y value if CAMERA_TRACKING_MODE_POINT (normalized 0..1, 0 is top, 1 is bottom).</field>
      <field type="float" name="radius" invalid="NaN">Current tracked radius if CAMERA_TRACKING_MODE_POINT (normalized 0..1, 0 is image left, 1 is image right).</field>
      <field type="float" name="rec_top_x" invalid="NaN">Current tracked rectangle top x value if CAMERA_TRACKING_MODE_RECTANGLE (normalized 0..1).</field>
      <field type="float" name="rec_top_y" invalid="NaN">Current tracked rectangle top y value if CAMERA_TRACKING_MODE_RECTANGLE (normalized 0..1).</field>
      <field type="float" name="rec_bottom_x" invalid="NaN">Current tracked rectangle bottom x value if CAMERA_TRACKING_MODE_RECTANGLE (normalized 0..1).</field>
      <field type="float" name="rec_bottom_y" invalid="NaN">Current tracked rectangle bottom y value if CAMERA_TRACKING_MODE_RECTANGLE (normalized 0..1).</field>
      <extensions/>
      <field type="uint8_t" name="camera_device_id" invalid="0">Camera id of a non-MAVLink camera attached to an autopilot (1-6); 0 if the component is a MAVLink camera.</field>
    </message>
    <message id="280" name="GIMBAL_MANAGER_INFORMATION">
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="uint32_t" name="cap_flags" enum="GIMBAL_MANAGER_CAP_FLAGS" display="bitmask">Bitmap of gimbal capability flags.</field>
      <field type="uint8_t" name="gimbal_device_id">Gimbal device ID that this gimbal manager is responsible for.</field>
      <field type="float" name="roll_min" units="rad">Minimum hardware roll angle (positive: rolling to the right, negative: rolling to the left)</field>
      <field type="float" name="roll_max" units="rad">Maximum hardware roll angle (positive: rolling to the right, negative: rolling to the left)</field>
      <field type="float" name="pitch_min" units="rad">Minimum pitch angle (positive: up, negative: down)</field>
      <field type="float" name="pitch_max" units="rad">Maximum pitch angle (positive: up, negative: down)</field>
      <field type="float" name="yaw_min" units="rad">Minimum yaw angle (positive: to the right, negative: to the left)</field>
      <field type="float" name="yaw_max" units="rad">Maximum yaw angle (positive: to the right, negative: to the left)</field>
    </message>
    <message id="281" name="GIMBAL_MANAGER_STATUS">
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="uint32_t" name="flags" enum="GIMBAL_MANAGER_FLAGS" display="bitmask">High level gimbal manager flags currently applied.</field>
      <field type="uint8_t" name="gimbal_device_id">Gimbal device ID that this gimbal manager is responsible for.</field>
      <field type="uint8_t" name="primary_control_sysid">System ID of MAVLink component with primary control, 0 for none.</field>
      <field type="uint8_t" name="primary_control_compid">Component ID of MAVLink component with primary control, 0 for none.</field>
      <field type="uint8_t" name="secondary_control_sysid">System ID of MAVLink component with secondary control, 0 for none.</field>
      <field type="uint8_t" name="secondary_control_compid">Component ID of MAVLink component with secondary control, 0 for none.</field>
    </message>
    <message id="282" name="GIMBAL_MANAGER_SET_ATTITUDE">
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint32_t" name="flags" enum="GIMBAL_MANAGER_FLAGS" display="bitmask">High level gimbal manager flags to use.</field>
      <field type="uint8_t" name="gimbal_device_id">Component ID of gimbal device to address (or 1-6 for non-MAVLink gimbal), 0 for all gimbal device components.</field>
      <field type="float[4]" name="q" invalid="[NaN]">Quaternion components, w, x, y, z (1 0 0 0 is the null-rotation).</field>
      <field type="float" name="angular_velocity_x" units="rad/s" invalid="NaN">X component of angular velocity, positive is rolling to the right, NaN to be ignored.</field>
      <field type="float" name="angular_velocity_y" units="rad/s" invalid="NaN">Y component of angular velocity, positive is pitching up, NaN to be ignored.</field>
      <field type="float" name="angular_velocity_z" units="rad/s" invalid="NaN">Z component of angular velocity, positive is yawing to the right, NaN to be ignored.</field>
    </message>
    <message id="283" name="GIMBAL_DEVICE_INFORMATION">
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="char[32]" name="vendor_name">Name of the gimbal vendor.</field>
      <field type="char[32]" name="model_name">Name of the gimbal model.</field>
      <field type="char[32]" name="custom_name">Custom name of the gimbal given to it by the user.</field>
      <field type="uint32_t" name="firmware_version">Version of the gimbal firmware.</field>
      <field type="uint32_t" name="hardware_version">Version of the gimbal hardware.</field>
      <field type="uint64_t" name="uid" invalid="0">UID of gimbal hardware (0 if unknown).</field>
      <field type="uint16_t" name="cap_flags" enum="GIMBAL_DEVICE_CAP_FLAGS" display="bitmask">Bitmap of gimbal capability flags.</field>
      <field type="uint16_t" name="custom_cap_flags" display="bitmask">Bitmap for use for gimbal-specific capability flags.</field>
      <field type="float" name="roll_min" units="rad" invalid="NaN">Minimum hardware roll angle.</field>
      <field type="float" name="roll_max" units="rad" invalid="NaN">Maximum hardware roll angle.</field>
      <field type="float" name="pitch_min" units="rad" invalid="NaN">Minimum hardware pitch angle.</field>
      <field type="float" name="pitch_max" units="rad" invalid="NaN">Maximum hardware pitch angle.</field>
      <field type="float" name="yaw_min" units="rad" invalid="NaN">Minimum hardware yaw angle.</field>
      <field type="float" name="yaw_max" units="rad" invalid="NaN">Maximum hardware yaw angle.</field>
      <extensions/>
      <field type="uint8_t" name="gimbal_device_id" invalid="0">This field is to be used if the gimbal manager and the gimbal device are the same component.</field>
      <field type="uint32_t" name="cap_flags2" enum="GIMBAL_DEVICE_CAP_FLAGS" invalid="0">Bitmap of gimbal capability flags (all 32 bits); cap_flags holds the low 16.</field>
    </message>
    <message id="284" name="GIMBAL_DEVICE_SET_ATTITUDE">
      <description>Low level message to control a gimbal device's attitude. This message is to be sent from the gimbal manager to the gimbal device component. The quaternion and angular velocities can be set to NaN according to use case. For the angles encoded in the quaternion and the angular velocities holds: If the flag GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME is set, then they are relative to the vehicle heading (vehicle frame). If the flag GIMBAL_DEVICE_FLAGS_YAW_IN_EARTH_FRAME is set, then they are relative to absolute North (earth frame). If neither of these flags are set, then (for backwards compatibility) it holds: If the flag GIMBAL_DEVICE_FLAGS_YAW_LOCK is set, then they are relative to absolute North (earth frame), else they are relative to the vehicle heading (vehicle frame). Setting both GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME and GIMBAL_DEVICE_FLAGS_YAW_IN_EARTH_FRAME is not allowed. These rules are to ensure backwards compatibility. New implementations should always set either GIMBAL_DEVICE_FLAGS_YAW_IN_VEHICLE_FRAME or GIMBAL_DEVICE_FLAGS_YAW_IN_EARTH_FRAME.</description>
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint16_t" name="flags" enum="GIMBAL_DEVICE_FLAGS" display="bitmask">Low level gimbal flags.</field>
      <field type="float[4]" name="q" invalid="[NaN]">Quaternion components, w, x, y, z (1 0 0 0 is the null-rotation). The frame is described in the message description. Set fields to NaN to be ignored.</field>
      <field type="float" name="angular_velocity_x" units="rad/s" invalid="NaN">X component of angular velocity (positive: rolling to the right). The frame is described in the message description. NaN to be ignored.</field>
      <field type="float" name="angular_velocity_y" units="rad/s" invalid="NaN">Y component of angular velocity (positive: pitching up). The frame is described in the message description. NaN to be ignored.</field>
      <field type="float" name="angular_velocity_z" units="rad/s" invalid="NaN">Z component of angular velocity (positive: yawing to the right). The frame is described in the message description. NaN to be ignored.</field>
    </message>
    <message id="285" name="GIMBAL_DEVICE_ATTITUDE_STATUS">
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint32_t" name="time_boot_ms" units="ms">Timestamp (time since system boot).</field>
      <field type="uint16_t" name="flags" enum="GIMBAL_DEVICE_FLAGS" display="bitmask">Current gimbal flags set.</field>
      <field type="float[4]" name="q">Quaternion components, w, x, y, z (1 0 0 0 is the null-rotation); frame per the YAW_IN_* flags.</field>
      <field type="float" name="angular_velocity_x" units="rad/s" invalid="NaN">X component of angular velocity (positive: rolling to the right).</field>
      <field type="float" name="angular_velocity_y" units="rad/s" invalid="NaN">Y component of angular velocity (positive: pitching up).</field>
      <field type="float" name="angular_velocity_z" units="rad/s" invalid="NaN">Z component of angular velocity (positive: yawing to the right).</field>
      <field type="uint32_t" name="failure_flags" display="bitmask" enum="GIMBAL_DEVICE_ERROR_FLAGS">Failure flags (0 for no failure)</field>
      <extensions/>
      <field type="float" name="delta_yaw" invalid="NaN" units="rad">Yaw angle relating the quaternions in earth and body frames.</field>
      <field type="float" name="delta_yaw_velocity" invalid="NaN" units="rad/s">Yaw angular velocity relating the angular velocities in earth and body frames.</field>
      <field type="uint8_t" name="gimbal_device_id" invalid="0">This field is to be used if the gimbal manager and the gimbal device are the same component.</field>
    </message>
    <message id="287" name="GIMBAL_MANAGER_SET_PITCHYAW">
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint32_t" name="flags" enum="GIMBAL_MANAGER_FLAGS" display="bitmask">High level gimbal manager flags to use.</field>
      <field type="uint8_t" name="gimbal_device_id">Component ID of gimbal device to address (or 1-6 for non-MAVLink gimbal), 0 for all gimbal device components.</field>
      <field type="float" name="pitch" units="rad" invalid="NaN">Pitch angle (positive: up, negative: down, NaN to be ignored).</field>
      <field type="float" name="yaw" units="rad" invalid="NaN">Yaw angle (positive: to the right, negative: to the left, NaN to be ignored).</field>
      <field type="float" name="pitch_rate" units="rad/s" invalid="NaN">Pitch angular rate (positive: up, negative: down, NaN to be ignored).</field>
      <field type="float" name="yaw_rate" units="rad/s" invalid="NaN">Yaw angular rate (positive: to the right, negative: to the left, NaN to be ignored).</field>
    </message>
    <message id="288" name="GIMBAL_MANAGER_SET_MANUAL_CONTROL">
      <field type="uint8_t" name="target_system">System ID</field>
      <field type="uint8_t" name="target_component">Component ID</field>
      <field type="uint32_t" name="flags" enum="GIMBAL_MANAGER_FLAGS" display="bitmask">High level gimbal manager flags.</field>
      <field type="uint8_t" name="gimbal_device_id">Component ID of gimbal device to address (or 1-6 for non-MAVLink gimbal), 0 for all gimbal device components.</field>
      <field type="float" name="pitch" invalid="NaN">Pitch angle unitless (-1..1, positive: up, negative: down, NaN to be ignored).</field>
      <field type="float" name="yaw" invalid="NaN">Yaw angle unitless (-1..1, positive: to the right, negative: to the left, NaN to be ignored).</field>
      <field type="float" name="pitch_rate" invalid="NaN">Pitch angular rate unitless (-1..1, positive: up, negative: down, NaN to be ignored).</field>
      <field type="float" name="yaw_rate" invalid="NaN">Yaw angular rate unitless (-1..1, positive: to the right, negative: to the left, NaN to be ignored).</field>
    </message>
  </messages>
</mavlink>
