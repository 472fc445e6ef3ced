find_package(CLI11 2 REQUIRED CONFIG)
find_package(nlohmann_json 3 REQUIRED CONFIG)

add_executable(resect main.cpp)
target_link_libraries(resect PRIVATE resection::resection CLI11::CLI11
  nlohmann_json::nlohmann_json)
if(RESECTION_HAVE_PROJ)
  target_link_libraries(resect PRIVATE resection::geodesy)
endif()
resection_warnings(resect)
target_compile_options(resect PRIVATE ${RESECTION_CLI_COMPILE_OPTIONS})
# build/<preset>/resect, the path the README's quick start runs.
set_target_properties(resect PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")

if(RESECTION_INSTALL)
  include(GNUInstallDirs)
  install(TARGETS resect RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
  install(FILES resect.1 DESTINATION "${CMAKE_INSTALL_MANDIR}/man1")
endif()
