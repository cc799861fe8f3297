# The CLI: a thin main over core/ (and nodes/ once graphs land).
file(GLOB _cli_srcs CONFIGURE_DEPENDS cli/*.cpp)
add_executable(envylight ${_cli_srcs})
target_link_libraries(envylight PRIVATE envy_core envy_nodes)
target_compile_options(envylight PRIVATE -Wall -Wextra -Wno-unused-parameter)
