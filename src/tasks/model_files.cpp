#include "pomdp_rl/tasks/model_files.h"

#include <tinyxml2.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>

namespace pomdp_rl {
namespace tasks {
namespace fs = std::filesystem;
namespace {

// A path that moves with the model's folder: relative, not empty, not a URI.
bool is_relative_file(const std::string& path) {
  return !path.empty() && path.find("://") == std::string::npos && fs::path(path).is_relative();
}

void load_xml(tinyxml2::XMLDocument& document, const fs::path& path) {
  if (document.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
    throw std::invalid_argument("model: " + path.string() + " cannot be read as XML (" + document.ErrorStr() + ")");
}

// The compiler's folders of an MJCF document (the first <compiler> that gives each one).
struct AssetFolders {
  std::string mesh, texture, asset;
};

void read_compiler(const tinyxml2::XMLElement* element, AssetFolders& folders) {
  for (; element; element = element->NextSiblingElement()) {
    if (std::string(element->Name()) == "compiler") {
      const auto take = [&](const char* name, std::string& into) {
        if (into.empty() && element->Attribute(name)) into = element->Attribute(name);
      };
      take("meshdir", folders.mesh);
      take("texturedir", folders.texture);
      take("assetdir", folders.asset);
    }
    read_compiler(element->FirstChildElement(), folders);
  }
}

}  // namespace

std::vector<std::string> files_a_model_names(const std::string& model_path) {
  const fs::path model(model_path), dir = fs::path(model_path).parent_path();
  std::vector<std::string> files;
  const auto add = [&](const fs::path& file) {
    const std::string normal = file.lexically_normal().string();
    if (std::find(files.begin(), files.end(), normal) == files.end()) files.push_back(normal);
  };
  tinyxml2::XMLDocument root;
  load_xml(root, model);
  if (model.extension() == ".urdf") {
    std::function<void(const tinyxml2::XMLElement*)> meshes = [&](const tinyxml2::XMLElement* e) {
      for (; e; e = e->NextSiblingElement()) {
        const char* name = e->Attribute("filename");
        if (std::string(e->Name()) == "mesh" && name && is_relative_file(name)) add(name);
        meshes(e->FirstChildElement());
      }
    };
    meshes(root.RootElement());
    return files;
  }
  // The documents of the model: the main file and every file it includes, however deep.
  std::vector<std::unique_ptr<tinyxml2::XMLDocument>> documents;
  std::vector<const tinyxml2::XMLElement*> tops = {root.RootElement()};
  AssetFolders folders;
  for (std::size_t i = 0; i < tops.size(); ++i) {
    std::function<void(const tinyxml2::XMLElement*)> includes = [&](const tinyxml2::XMLElement* e) {
      for (; e; e = e->NextSiblingElement()) {
        const char* name = e->Attribute("file");
        if (std::string(e->Name()) == "include" && name && is_relative_file(name) &&
            std::find(files.begin(), files.end(), fs::path(name).lexically_normal().string()) == files.end()) {
          add(name);
          documents.push_back(std::make_unique<tinyxml2::XMLDocument>());
          load_xml(*documents.back(), dir / name);
          tops.push_back(documents.back()->RootElement());
        }
        includes(e->FirstChildElement());
      }
    };
    includes(tops[i]);
    read_compiler(tops[i], folders);
  }
  for (const auto* top : tops) {
    std::function<void(const tinyxml2::XMLElement*)> assets = [&](const tinyxml2::XMLElement* e) {
      for (; e; e = e->NextSiblingElement()) {
        const std::string kind = e->Name();
        const char* name = e->Attribute("file");
        if (name && is_relative_file(name) && (kind == "mesh" || kind == "texture" || kind == "hfield" || kind == "skin")) {
          const std::string& folder = kind == "mesh" ? folders.mesh : kind == "texture" ? folders.texture : std::string();
          const std::string& base = folder.empty() ? folders.asset : folder;
          if (base.empty() || is_relative_file(base)) add(fs::path(base) / name);
        }
        assets(e->FirstChildElement());
      }
    };
    assets(top);
  }
  return files;
}

std::string model_place_in_copy(const std::string& model_path, const std::vector<std::string>& named) {
  std::size_t climb = 0;
  for (const auto& file : named) {
    std::size_t up = 0;
    for (const auto& part : fs::path(file)) {
      if (part != "..") break;
      ++up;
    }
    climb = std::max(climb, up);
  }
  fs::path folder = fs::absolute(model_path).lexically_normal().parent_path(), place = fs::path(model_path).filename();
  for (std::size_t k = 0; k < climb; ++k) {
    if (folder == folder.root_path())
      throw std::invalid_argument("model: " + model_path + " names a file above the filesystem's root");
    place = folder.filename() / place;
    folder = folder.parent_path();
  }
  return place.string();
}

}  // namespace tasks
}  // namespace pomdp_rl
