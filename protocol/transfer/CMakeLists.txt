# skytrack::transfer — chunked transfers on top of the generated messages: the template upload
# (selective repeat, CRC-32) and sampled-frame reassembly. Pure state machines, time passed in;
# built in the fuzz build too (clang-14), so no g++-only library features.
skytrack_library(NAME transfer SOURCES src/template_upload.cpp src/frame_transfer.cpp
  PUBLIC skytrack::protocol skytrack::shared)
