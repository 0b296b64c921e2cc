lcl_add_module(io
  SOURCES
    src/atomic_file.cpp
    src/g2o_information.cpp
    src/g2o_reader.cpp
    src/g2o_writer.cpp
  DEPENDS lcl::core lcl::factors)
