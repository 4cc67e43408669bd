# The live video stream end to end through real GStreamer pipelines on 127.0.0.1: in-process sender and
# receiver, and the real skytrack-payload process played by gst-launch-1.0 and by the receiver.
skytrack_test(NAME loopback_video SOURCES test_video_stream.cpp
              LIBS skytrack::video skytrack::videolink skytrack::testsupport opencv_imgproc LABELS loopback TIMEOUT 120)
skytrack_test(NAME loopback_payload_video SOURCES test_payload_video.cpp
              LIBS skytrack::videolink skytrack::protocol skytrack::transfer skytrack::testsupport opencv_imgcodecs LABELS loopback TIMEOUT 120)
add_dependencies(loopback_payload_video skytrack-payload)
# The ground station's side: gcs::LiveVideo playing a real stream (the payload's sender, in-process), falling
# back to the sampled frames when it stops or never comes, and bounding the picture size.
skytrack_test(NAME loopback_gcs_live_video SOURCES test_live_video.cpp
              LIBS skytrack::gcs_client skytrack::video skytrack::testsupport opencv_imgproc LABELS loopback TIMEOUT 120)
