# skytrack::transfer — chunked transfers on top of the generated messages: the template upload
# (selective repeat, CRC-32) and sampled-frame reassembly. Pure state machines, time passed in;
# built in the fuzz build too (clang-14), so no g++-only library features.
add_library(skytrack_transfer STATIC src/template_upload.cpp src/frame_transfer.cpp)
add_library(skytrack::transfer ALIAS skytrack_transfer)
target_include_directories(skytrack_transfer PUBLIC include)
target_link_libraries(skytrack_transfer PUBLIC skytrack::protocol skytrack::shared)
skytrack_warnings(skytrack_transfer)
