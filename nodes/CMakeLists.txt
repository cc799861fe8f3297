envy_module(envy_nodes . envy_core)
