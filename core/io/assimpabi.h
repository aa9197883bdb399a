#pragma once
// The interface of the phong_assimp module (core/io/assimp/assimpmodule.cpp, every Assimp call
// of the project), which core/io/modelimport.cpp loads at run time. Both are built together,
// so the project's C++ types cross, as with the GL backend (app/glbackend/glbackend.h).
#include "core/io/error.h"
#include "core/io/modelimport.h"

#include <string>

extern "C" {
/// 1 when Assimp has a reader for `extension` (".obj", lower case, with the dot).
int phongAssimpSupports(const char *extension);
/// Every extension Assimp reads, as "*.3ds;*.obj;...".
void phongAssimpExtensions(std::string *out);
/// Assimp's version, "major.minor.patch".
void phongAssimpVersion(std::string *out);
/// Assimp's part of core::importModel on `path` (already checked: a regular, non-empty file of a
/// supported extension that passed its format's pre-check), or on `offText` when it is not
/// empty (the canonical OFF text of that pre-check): 1 and `out` filled, or 0 and `error`.
int phongAssimpImport(const std::string *path, const std::string *offText, const core::ImportOptions *options,
                      core::ImportedModel *out, core::Error *error);
}
