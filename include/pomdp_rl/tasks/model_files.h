// The files a model file names beside itself: what a run folder copies with the model so that
// the copy loads without the originals, and what a checkpoint binds by content.
#pragma once

#include "pomdp_rl/base/layers.h"

#include <string>
#include <vector>

namespace pomdp_rl {
namespace tasks {

// Every file an MJCF or URDF model names by a relative path, relative to the model's folder and
// lexically normal (it may begin with ".."), each once, in the order they are named:
// - MJCF: <include file>, followed into the included files (MuJoCo reads every include relative
//   to the main file's folder), and the file of <mesh>, <texture>, <hfield> and <skin> elements,
//   under the <compiler>'s meshdir, texturedir or assetdir;
// - URDF: the filename of <mesh> elements.
// Absolute paths and URIs (package://, file://) are not listed: they do not move with a folder.
// Throws std::invalid_argument naming "model" and the file when a model or an included file
// cannot be read or parsed.
std::vector<std::string> files_a_model_names(const std::string& model_path);

// Where a copy of the model goes, relative to the folder that holds the copies (a run's task/),
// so that every file it names keeps its place relative to it: beside the copies when no named
// file lies above the model's folder, else under as many of its parent folders as the deepest
// "../" climbs (a model at robots/arm/model.xml naming ../parts/pole.xml is copied to
// arm/model.xml, the part to parts/pole.xml). Throws std::invalid_argument naming "model" when a
// named file climbs above the filesystem's root.
std::string model_place_in_copy(const std::string& model_path, const std::vector<std::string>& named);

}  // namespace tasks
}  // namespace pomdp_rl
