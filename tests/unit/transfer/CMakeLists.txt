skytrack_test(NAME unit_transfer SOURCES test_template_upload.cpp test_frame_transfer.cpp
              LIBS skytrack::transfer LABELS unit)
