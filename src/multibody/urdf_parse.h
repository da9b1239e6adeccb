#pragma once
// URDF text -> urdfdom model, for the loader (model_loader.cpp); internal to
// src/multibody. Every rejection names the file; defects confined to
// <visual> or <collision> elements become warnings naming the link (the
// model uses neither), everything else stays fatal.
#include <map>
#include <string>
#include <vector>

#include <urdf_model/model.h>
#include <urdf_world/types.h>

namespace dircon::multibody::detail {

struct ParsedUrdf {
  urdf::ModelInterfaceSharedPtr model;
  std::vector<std::string> warnings;  ///< each prefixed with the file name
};

/// Parses `urdf_xml`. If urdfdom refuses it (or logs an error), the text is
/// parsed again without any <visual> and <collision> element; if that
/// succeeds, each link whose own visual or collision elements urdfdom cannot
/// parse is named in a warning and the stripped model is returned. Throws
/// InputError naming `source` otherwise.
ParsedUrdf parseUrdf(const std::string& urdf_xml, const std::string& source);

/// Which of lower/upper a joint's <limit> spells out. urdfdom reads an absent
/// attribute as 0, so an explicit [0, 0] range cannot be told from none
/// without the XML itself.
struct LimitAttributes {
  bool lower = false, upper = false, velocity = false;
};
std::map<std::string, LimitAttributes> limitAttributes(const std::string& urdf_xml);

}  // namespace dircon::multibody::detail
