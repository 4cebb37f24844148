// layering_check ROOT LAYERS_FILE DIR...: prints every include against the layer order of
// LAYERS_FILE in ROOT/DIR... (tests/layering/layering.h); exit 0 when there is none, 1 when
// there are, 2 on a bad layers file or root.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "tests/layering/layering.h"

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: layering_check ROOT LAYERS_FILE DIR...\n");
    return 2;
  }
  try {
    const auto layers = clearrig::layering::ParseLayers(argv[2]);
    const std::vector<std::string> dirs(argv + 3, argv + argc);
    const auto violations = clearrig::layering::Check(argv[1], dirs, layers);
    for (const auto& v : violations) std::printf("%s\n", v.Text().c_str());
    std::printf("layering: %zu layers, %zu modules, %zu violations\n", layers.layers.size(), layers.layer_of.size(),
                violations.size());
    return violations.empty() ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "layering_check: %s\n", e.what());
    return 2;
  }
}
