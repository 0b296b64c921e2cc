# lcl_add_module(NAME SOURCES ... DEPENDS ... [PRIVATE_DEPENDS ...])
# One library per module: lcl_<name>, alias lcl::<name>, public headers in <name>/include.
set(LCL_MODULES "" CACHE INTERNAL "")

function(lcl_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(LCL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

function(lcl_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPENDS;PRIVATE_DEPENDS" ${ARGN})
  add_library(lcl_${name} ${ARG_SOURCES})
  add_library(lcl::${name} ALIAS lcl_${name})
  set_target_properties(lcl_${name} PROPERTIES EXPORT_NAME ${name} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(lcl_${name} PUBLIC cxx_std_17)
  target_include_directories(lcl_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(lcl_${name} PUBLIC ${ARG_DEPENDS} PRIVATE ${ARG_PRIVATE_DEPENDS})
  lcl_warnings(lcl_${name})
  install(TARGETS lcl_${name} EXPORT lclTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  set(LCL_MODULES ${LCL_MODULES} lcl::${name} CACHE INTERNAL "")
endfunction()
