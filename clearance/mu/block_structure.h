#pragma once
// Block structures of the uncertainty Delta for the structured singular value mu.

#include <string>
#include <vector>

namespace clearance::mu {

/// Kind of one uncertainty block.
enum class BlockKind {
  kRealScalar,     ///< delta * I_size, delta real
  kComplexScalar,  ///< delta * I_size, delta complex
  kComplexFull,    ///< a full complex size x size matrix
};

/// One diagonal block of Delta. Plain value type.
struct Block {
  BlockKind kind = BlockKind::kComplexScalar;  ///< what the block is
  int size = 1;                                ///< repetitions (scalars) or dimension (full)
  std::string name;                            ///< optional label (parameter name)
};

/// Delta = blockdiag(Delta_1, ..., Delta_k); all blocks square. Plain value type.
struct BlockStructure {
  std::vector<Block> blocks;  ///< the blocks, in the order of M's rows/columns

  /// Sum of block sizes (the dimension n of M). Throws std::invalid_argument via Validate().
  int Dimension() const;
  /// Row offset of each block within M.
  std::vector<int> Offsets() const;
  /// True when at least one block is real.
  bool HasReal() const;
  /// True when every block is real.
  bool AllReal() const;
  /// Throws std::invalid_argument when empty or a block size is < 1.
  void Validate() const;
};

/// `count` real scalar blocks of size 1 (one per parameter).
BlockStructure RealScalars(int count);
/// `count` complex scalar blocks of size 1.
BlockStructure ComplexScalars(int count);

}  // namespace clearance::mu
