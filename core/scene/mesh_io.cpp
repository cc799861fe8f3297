// readMesh(): the dispatch by extension, and VTK's OBJ reader. OFF, PLY and STL have our
// own readers (mesh_off.cpp, mesh_ply.cpp, mesh_stl.cpp): VTK has no OFF reader, and its
// PLY and STL readers crashed on malformed files.
#include <vtkCallbackCommand.h>
#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkExecutive.h>
#include <vtkNew.h>
#include <vtkOBJReader.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "core/scene/mesh_readers.h"
#include "core/util/error.h"

namespace envy {

namespace {

// ---------------------------------------------------------------------------------------
// OBJ, through VTK

/// Collects VTK's error messages from a reader instead of letting them go to stderr,
/// so they can be part of the envy::Error.
struct VtkErrors {
    std::string message;
    static void onError(vtkObject*, unsigned long, void* clientData, void* callData) {
        auto* self = static_cast<VtkErrors*>(clientData);
        std::string msg = callData ? static_cast<const char*>(callData) : "error";
        // VTK prefixes "ClassName (0x...): "; the user does not need the pointer.
        // Warnings come as "Warning: In FILE, line N\nClass (0x…): text".
        if (size_t p = msg.rfind("): "); p != std::string::npos) msg = msg.substr(p + 3);
        while (!msg.empty() && std::isspace(static_cast<unsigned char>(msg.back()))) msg.pop_back();
        if (self->message.empty()) self->message = msg;
    }
};

MeshData fromPolyData(vtkPolyData* pd, const std::string& path) {
    MeshData mesh;
    vtkPoints* pts = pd ? pd->GetPoints() : nullptr;
    if (!pts || pts->GetNumberOfPoints() == 0) throw Error(path, "no vertices read");
    const vtkIdType np = pts->GetNumberOfPoints();
    mesh.positions.resize(size_t(np));
    for (vtkIdType i = 0; i < np; ++i) {
        double p[3];
        pts->GetPoint(i, p);
        mesh.positions[size_t(i)] = Vec3(float(p[0]), float(p[1]), float(p[2]));
    }
    // Polygons are fan-triangulated (they are convex in every file we know of), strips
    // unrolled with alternating winding; vertices and lines carry no surface.
    vtkIdType n = 0;
    const vtkIdType* ids = nullptr;
    vtkCellArray* polys = pd->GetPolys();
    for (polys->InitTraversal(); polys->GetNextCell(n, ids);)
        for (vtkIdType k = 1; k + 1 < n; ++k)
            mesh.triangles.emplace_back(uint32_t(ids[0]), uint32_t(ids[k]), uint32_t(ids[k + 1]));
    vtkCellArray* strips = pd->GetStrips();
    for (strips->InitTraversal(); strips->GetNextCell(n, ids);)
        for (vtkIdType k = 0; k + 2 < n; ++k) {
            if (k % 2 == 0)
                mesh.triangles.emplace_back(uint32_t(ids[k]), uint32_t(ids[k + 1]), uint32_t(ids[k + 2]));
            else
                mesh.triangles.emplace_back(uint32_t(ids[k + 1]), uint32_t(ids[k]), uint32_t(ids[k + 2]));
        }
    if (mesh.triangles.empty()) throw Error(path, "no triangles or polygons read");
    return mesh;
}

template <class Reader>
MeshData readWithVtk(const std::string& path, const char* format) {
    vtkNew<Reader> reader;
    VtkErrors errors;
    vtkNew<vtkCallbackCommand> cb;
    cb->SetCallback(&VtkErrors::onError);
    cb->SetClientData(&errors);
    reader->AddObserver(vtkCommand::ErrorEvent, cb);
    reader->AddObserver(vtkCommand::WarningEvent, cb);
    // The pipeline reports "Algorithm … returned failure" on its own object.
    reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, cb);
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkPolyData* out = reader->GetOutput();
    const bool empty = !out || !out->GetPoints() || out->GetNumberOfPoints() == 0;
    if (empty && !errors.message.empty())
        throw Error(path, std::string("not a readable ") + format + " file (VTK: " + errors.message + ")");
    return fromPolyData(out, path);
}

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

}  // namespace

MeshData readMesh(const std::string& path) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw Error(path, "mesh file not found");
    if (std::filesystem::is_directory(path, ec)) throw Error(path, "is a directory, not a mesh file");
    // A device or a pipe ("/dev/zero") would be read forever.
    if (!std::filesystem::is_regular_file(path, ec)) throw Error(path, "is not a regular file, not a mesh file");
    {
        // VTK readers report an unreadable file only on stderr; check first.
        std::ifstream probe(path, std::ios::binary);
        if (!probe) throw Error(path, "cannot open mesh file");
    }
    const std::string ext = lowerExtension(path);
    if (ext == ".off") return readOff(path, readMeshFile(path));
    if (ext == ".ply") return readPly(path, readMeshFile(path));
    if (ext == ".obj") return readWithVtk<vtkOBJReader>(path, "OBJ");
    if (ext == ".stl") return readStl(path, readMeshFile(path));
    throw Error(path, "unknown mesh format '" + ext + "' (.off, .ply, .obj and .stl are read)");
}

}  // namespace envy
