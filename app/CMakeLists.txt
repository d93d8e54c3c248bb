add_subdirectory(cli)
if(ACUMEN_BUILD_IDE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ide/CMakeLists.txt)
  add_subdirectory(ide)
endif()
