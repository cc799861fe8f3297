# The CLI (docs/cli.md): thin verbs over core/ and nodes/.
file(GLOB _cli_srcs CONFIGURE_DEPENDS cli/*.cpp)
add_executable(envylight ${_cli_srcs})
target_link_libraries(envylight PRIVATE envy_core envy_nodes)
target_compile_options(envylight PRIVATE -Wall -Wextra -Wno-unused-parameter)

# The GUI (docs/gui.md): everything but main() in a library the GUI tests link too.
find_package(Qt5 COMPONENTS Widgets REQUIRED)
file(GLOB _gui_srcs CONFIGURE_DEPENDS gui/*.cpp)
list(REMOVE_ITEM _gui_srcs ${CMAKE_CURRENT_SOURCE_DIR}/gui/main.cpp)
add_library(envy_gui STATIC ${_gui_srcs})
set_target_properties(envy_gui PROPERTIES AUTOMOC ON)
target_link_libraries(envy_gui PUBLIC envy_core envy_nodes Qt5::Widgets)
target_compile_options(envy_gui PRIVATE -Wall -Wextra -Wno-unused-parameter)
add_executable(envylight-gui gui/main.cpp)
target_link_libraries(envylight-gui PRIVATE envy_gui)
