lcl_add_test(lcl_io_tests
  SOURCES
    atomic_file_test.cpp
    output_files_test.cpp
    g2o_errors_test.cpp
    g2o_information_test.cpp
    g2o_roundtrip_test.cpp
    g2o_shared_data_test.cpp
  LIBS lcl::io)

lcl_add_test(lcl_trajectory_tests
  SOURCES
    trajectory_association_test.cpp
    trajectory_formats_test.cpp
    trajectory_real_data_test.cpp
    trajectory_scr_test.cpp
  LIBS lcl::io)
