#pragma once
// The dashboard's static files, embedded in the binary at build time from web/assets/ (the
// generated web_assets.cc). There is no filesystem document root: only these are ever served.

#include <string_view>

namespace clearrig::web {

/// One embedded file.
struct Asset {
  std::string_view path;          ///< URL path, e.g. "/app.js" ("/index.html" is also "/")
  std::string_view content_type;  ///< MIME type with charset for text
  std::string_view data;          ///< file contents
};

/// The embedded file served at `path`, or nullptr. "/" maps to "/index.html". Exact match only.
const Asset* FindAsset(std::string_view path);

}  // namespace clearrig::web
