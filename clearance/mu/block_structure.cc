#include "clearance/mu/block_structure.h"

#include <stdexcept>

namespace clearance::mu {

void BlockStructure::Validate() const {
  if (blocks.empty()) throw std::invalid_argument("BlockStructure.blocks: empty");
  for (size_t i = 0; i < blocks.size(); ++i) {
    if (blocks[i].size < 1) {
      throw std::invalid_argument("BlockStructure.blocks[" + std::to_string(i) + "].size < 1");
    }
  }
}

int BlockStructure::Dimension() const {
  Validate();
  int n = 0;
  for (const auto& b : blocks) n += b.size;
  return n;
}

std::vector<int> BlockStructure::Offsets() const {
  std::vector<int> off;
  int n = 0;
  for (const auto& b : blocks) {
    off.push_back(n);
    n += b.size;
  }
  return off;
}

bool BlockStructure::HasReal() const {
  for (const auto& b : blocks) {
    if (b.kind == BlockKind::kRealScalar) return true;
  }
  return false;
}

bool BlockStructure::AllReal() const {
  for (const auto& b : blocks) {
    if (b.kind != BlockKind::kRealScalar) return false;
  }
  return !blocks.empty();
}

BlockStructure RealScalars(int count) {
  BlockStructure s;
  for (int i = 0; i < count; ++i) s.blocks.push_back({BlockKind::kRealScalar, 1, ""});
  return s;
}

BlockStructure ComplexScalars(int count) {
  BlockStructure s;
  for (int i = 0; i < count; ++i) s.blocks.push_back({BlockKind::kComplexScalar, 1, ""});
  return s;
}

}  // namespace clearance::mu
