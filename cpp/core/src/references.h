// Internal: how readers open the files a model refers to (a .gltf's buffers and images, an OBJ's
// .mtl and textures). References resolve among ReadOptions::side_files, then inside
// ReadOptions::base_dir, and never outside it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "formwerk/core/io.h"

namespace formwerk::detail {

// The reference as a clean relative path ("a/b.png"), or "" when it is absolute, a URL, contains a
// NUL or climbs above the model's folder with "..".
std::string normalized_reference(const std::string& uri);

// Reads the referenced file into *bytes; false with the reason in *why (one phrase, naming the
// reference) when it is refused or missing.
bool read_reference(const ReadOptions& options, const std::string& uri, std::vector<uint8_t>* bytes, std::string* why);

}  // namespace formwerk::detail
