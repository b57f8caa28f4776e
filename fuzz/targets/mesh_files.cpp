// Object meshes (OBJ, STL, PLY) read with assimp: the input is a bundle, every file is loaded.
#include "fuzz_input.h"

#include <mesh_tools.h>

#include <pipe/error.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto dir = pipeline::fuzz::write_bundle(data, size, "mesh.obj");
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    try {
      pipeline::glove::load_mesh(entry.path());
    } catch (const pipeline::Error&) {
    }
  }
  return 0;
}
