# Every third-party library comes from Debian 12's packages (see docs/building.md).
# The calls are those verified in shared/PLATFORM.md.
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Imath 3 CONFIG REQUIRED)
find_package(OpenEXR 3 CONFIG REQUIRED)
# OpenColorIO 2.1's CMake config is broken on Debian: use pkg-config.
pkg_check_modules(OCIO REQUIRED IMPORTED_TARGET GLOBAL OpenColorIO>=2.1)
find_package(embree 3 CONFIG REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(nlohmann_json 3 CONFIG REQUIRED)
find_package(TBB CONFIG REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET GLOBAL stb)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOGeometry IOPLY)
if(ENVY_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
