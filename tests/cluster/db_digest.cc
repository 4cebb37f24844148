// db_digest A.db B.db: exit 0 when the two result databases hold the same results row for row
// (tests/support/db_dump.h: samples, boxes, estimates, mu points, HIL runs, stage summaries and
// flags; ids and times left out), else 1 with the first differing rows. Used by the Slurm test.
#include <iostream>

#include "tests/support/db_dump.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: db_digest A.db B.db\n";
    return 2;
  }
  try {
    const auto a = clearrig::test_support::LoadDump(argv[1]);
    const auto b = clearrig::test_support::LoadDump(argv[2]);
    int shown = 0;
    for (const auto& [k, v] : a.rows) {
      const auto it = b.rows.find(k);
      if (it == b.rows.end() || it->second != v) {
        if (shown++ < 5) std::cerr << "db_digest: row " << k << (it == b.rows.end() ? " missing in " + std::string(argv[2]) : " differs") << "\n";
      }
    }
    for (const auto& [k, v] : b.rows)
      if (!a.rows.count(k) && shown++ < 5) std::cerr << "db_digest: row " << k << " only in " << argv[2] << "\n";
    std::cout << a.rows.size() << " rows in " << argv[1] << ", " << b.rows.size() << " in " << argv[2] << ", "
              << shown << " differ\n";
    return shown == 0 && a.rows.size() == b.rows.size() ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "db_digest: " << e.what() << "\n";
    return 2;
  }
}
