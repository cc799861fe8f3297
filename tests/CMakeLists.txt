include(GoogleTest)
envy_tests(envy_util_tests      core/util      envy_util)
envy_tests(envy_image_tests     core/image     envy_image)
envy_tests(envy_envmap_tests    core/envmap    envy_envmap)
envy_tests(envy_scene_tests     core/scene     envy_scene)
envy_tests(envy_transport_tests core/transport envy_transport)
envy_tests(envy_prt_tests       core/prt       envy_prt)
envy_tests(envy_edit_tests      core/edit      envy_edit)
envy_tests(envy_nodes_tests     nodes          envy_nodes)
envy_tests(envy_cli_tests       app            envy_core envy_nodes)
if(TARGET envy_cli_tests)
  # The CLI tests run the real binary, as a user would.
  add_dependencies(envy_cli_tests envylight)
  target_compile_definitions(envy_cli_tests PRIVATE ENVY_CLI="$<TARGET_FILE:envylight>")
endif()

# The GUI tests drive the real widgets on Qt's offscreen platform (no display needed), with
# their own main() (a QApplication must exist first), so not through envy_tests().
if(TARGET envy_gui)
  file(GLOB _gui_test_srcs CONFIGURE_DEPENDS gui/*.cpp)
  add_executable(envy_gui_tests ${_gui_test_srcs})
  find_package(Qt5 COMPONENTS Test REQUIRED)  # QTest: key clicks through the shortcut map
  target_link_libraries(envy_gui_tests PRIVATE envy_gui GTest::gtest Qt5::Test)
  target_compile_definitions(envy_gui_tests PRIVATE ENVY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(envy_gui_tests DISCOVERY_TIMEOUT 60
    PROPERTIES TIMEOUT 120 ENVIRONMENT QT_QPA_PLATFORM=offscreen)

  # Once on a real X server: Xvfb, started by the test itself (skipped, saying so, only when
  # Xvfb is not installed). envylight-gui --screenshot is run as a user runs it.
  add_executable(envy_gui_xcb_tests gui_xcb/xcb_screenshot_test.cpp)
  target_link_libraries(envy_gui_xcb_tests PRIVATE envy_gui GTest::gtest)
  target_compile_definitions(envy_gui_xcb_tests PRIVATE ENVY_GUI_BIN="$<TARGET_FILE:envylight-gui>")
  add_dependencies(envy_gui_xcb_tests envylight-gui)
  add_test(NAME gui_xcb_screenshot COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/gui_xcb/run_under_xvfb.sh $<TARGET_FILE:envy_gui_xcb_tests>)
  set_tests_properties(gui_xcb_screenshot PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 ENVIRONMENT QT_QPA_PLATFORM=xcb)
endif()

# scripts/apt-lock.sh (setup.sh, fetch-samples.sh) waits for another package manager's lock.
add_test(NAME scripts.apt_lock_wait COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scripts/apt_lock_test.sh)
