envy_module(envy_util      util      glm::glm TBB::tbb Threads::Threads)
envy_module(envy_image     image     envy_util OpenEXR::OpenEXR Imath::Imath PkgConfig::OCIO PkgConfig::STB nlohmann_json::nlohmann_json)
# The project's OCIO config in the source tree: the last place projectOcioConfigPath() looks.
target_compile_definitions(envy_image PRIVATE ENVY_DEFAULT_OCIO_CONFIG="${PROJECT_SOURCE_DIR}/config/ocio/config.ocio")
envy_module(envy_envmap    envmap    envy_image)
envy_module(envy_scene     scene     envy_util nlohmann_json::nlohmann_json embree ${VTK_LIBRARIES})
envy_module(envy_transport transport envy_envmap envy_scene)
envy_module(envy_prt       prt       envy_transport)
envy_module(envy_edit      edit      envy_transport)
vtk_module_autoinit(TARGETS envy_scene MODULES ${VTK_LIBRARIES})

# envy_core: the whole Qt-free engine, as DESIGN.md names it.
add_library(envy_core INTERFACE)
target_link_libraries(envy_core INTERFACE envy_util envy_image envy_envmap envy_scene envy_transport envy_prt envy_edit)
