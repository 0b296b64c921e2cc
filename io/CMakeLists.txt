lcl_add_module(io
  SOURCES
    src/atomic_file.cpp
    src/g2o_information.cpp
    src/output_files.cpp
    src/interrupt_cleanup.cpp
    src/g2o_reader.cpp
    src/g2o_writer.cpp
    src/association.cpp
    src/extrinsics.cpp
    src/loops.cpp
    src/nclt.cpp
    src/scr_poses.cpp
    src/sgloc.cpp
    src/trajectory_parsing.cpp
    src/trajectory_read.cpp
    src/trajectory_write.cpp
  DEPENDS lcl::core lcl::factors)
