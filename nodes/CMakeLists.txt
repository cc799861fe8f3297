envy_module(envy_nodes . envy_core)
# One file per node type lives in types/ (STYLE.md, "Nodes").
file(GLOB _envy_node_types CONFIGURE_DEPENDS types/*.cpp)
target_sources(envy_nodes PRIVATE ${_envy_node_types})
