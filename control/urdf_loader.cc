// URDF through urdfdom. urdfdom reports its own errors (malformed XML, a link with two
// parents, a missing link) only through console_bridge and returns null; a capturing
// console_bridge handler turns them into the InputError's message. Our own rules (no
// <inertial> on a moving link, floating and planar joints) name the element themselves.

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "control/robot_loader.h"
#include "io/input_error.h"

namespace finemotion::control {
namespace {

// Keeps the first error urdfdom logs; the global handler is swapped only under a lock.
class CapturingHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) {
      first_error = text;
    }
  }
  std::string first_error;
};

std::mutex& ParserMutex() {
  static std::mutex mutex;
  return mutex;
}

io::InputError UrdfError(const std::string& file, const std::string& element,
                         const std::string& message) {
  io::InputLocation where;
  where.file = file;
  where.field = element;
  return io::InputError(where, message);
}

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

// The link's <inertial>: the centre of mass and the inertia's axes are its <origin>.
MassProperties ToMass(const urdf::Inertial& inertial) {
  MassProperties mass;
  mass.mass = inertial.mass;
  const Eigen::Isometry3d X_LC = ToIsometry(inertial.origin);
  mass.com = X_LC.translation();
  Eigen::Matrix3d I;
  I << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy, inertial.iyz,
      inertial.ixz, inertial.iyz, inertial.izz;
  mass.inertia_com = X_LC.linear() * I * X_LC.linear().transpose();
  return mass;
}

struct Builder {
  const std::string& file;
  RobotModel& model;

  void AddChildren(const urdf::Link& link, int frame) {
    for (const urdf::JointSharedPtr& joint : link.child_joints) {
      const urdf::LinkSharedPtr child = [&] {
        urdf::LinkSharedPtr found;
        for (const urdf::LinkSharedPtr& candidate : link.child_links) {
          if (candidate->name == joint->child_link_name) found = candidate;
        }
        return found;
      }();
      const std::string element = "joint '" + joint->name + "'";
      if (!child) throw UrdfError(file, element, "its child link is missing");
      for (const LinkFrame& known : model.frames) {
        if (known.name == child->name) {
          throw UrdfError(file, element,
                          "closes a kinematic loop: link '" + child->name +
                              "' is already in the tree (closed chains are not supported)");
        }
      }
      const Eigen::Isometry3d X_LpJ = ToIsometry(joint->parent_to_joint_origin_transform);
      int child_frame = 0;
      try {
        switch (joint->type) {
          case urdf::Joint::FIXED:
            child_frame =
                AddFixedLink(model, child->name, frame, X_LpJ,
                             child->inertial ? ToMass(*child->inertial) : MassProperties{});
            break;
          case urdf::Joint::REVOLUTE:
          case urdf::Joint::CONTINUOUS:
          case urdf::Joint::PRISMATIC: {
            if (!child->inertial) {
              throw UrdfError(file, "link '" + child->name + "'",
                              "no <inertial>: a link moved by a joint (" + joint->name +
                                  ") needs its mass and inertia");
            }
            const Eigen::Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
            if (!(axis.norm() > 0) || !axis.allFinite()) {
              throw UrdfError(file, element, "<axis> must be a non-zero vector");
            }
            // Our joint frame J turns the URDF axis onto z: J = U R_a with R_a e_z = a. The
            // URDF child link is then L = U Rot(a, q) = B R_aᵀ, so X_BL = R_aᵀ.
            const Eigen::Matrix3d R_a =
                Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized())
                    .toRotationMatrix();
            Eigen::Isometry3d X_LpJ_z = X_LpJ;
            X_LpJ_z.linear() = X_LpJ.linear() * R_a;
            Eigen::Isometry3d X_BL = Eigen::Isometry3d::Identity();
            X_BL.linear() = R_a.transpose();
            child_frame = AddJoint(model, joint->name,
                                   joint->type == urdf::Joint::PRISMATIC ? JointType::kPrismatic
                                                                         : JointType::kRevolute,
                                   frame, X_LpJ_z, child->name, X_BL, ToMass(*child->inertial));
            break;
          }
          case urdf::Joint::FLOATING:
            throw UrdfError(file, element,
                            "type floating is not supported (revolute, continuous, prismatic, "
                            "fixed); the free object is the built-in 'free'");
          case urdf::Joint::PLANAR:
            throw UrdfError(file, element,
                            "type planar is not supported (revolute, continuous, prismatic, "
                            "fixed); the planar free object is the built-in 'free2d'");
          default:
            throw UrdfError(file, element,
                            "unknown joint type (revolute, continuous, prismatic, fixed)");
        }
      } catch (const io::InputError&) {
        throw;
      } catch (const std::invalid_argument& e) {
        throw UrdfError(file, element, e.what());
      }
      AddChildren(*child, child_frame);
    }
  }
};

// Deeper element nesting is refused before urdfdom sees the text: its XML parser (TinyXML
// 2.6) recurses once per level and overflowed the stack on 10^5 nested elements (found with
// fuzz/urdf_loader_fuzzer.cc on such an input). A URDF nests 4 deep (robot, link, inertial,
// origin).
constexpr int kMaxElementDepth = 100;
// Links a URDF may hold (ParseUrdf says why there is a bound); kMaxDof of them move.
constexpr std::size_t kMaxLinks = 1000;

// The deepest element nesting of `xml`, counted as TinyXML reads it: comments, CDATA,
// declarations and processing instructions open no element, an empty-element tag (<a/>)
// closes its own, quoted attribute values may hold '>'. It errs towards more depth on a
// malformed file, which only turns urdfdom's rejection into ours.
int MaxElementDepth(std::string_view xml) {
  const auto skip_past = [&xml](std::size_t from, std::string_view end) {
    const std::size_t at = xml.find(end, from);
    return at == std::string_view::npos ? xml.size() : at + end.size();
  };
  int depth = 0;
  int deepest = 0;
  std::size_t i = 0;
  while ((i = xml.find('<', i)) != std::string_view::npos) {
    const std::string_view rest = xml.substr(i);
    if (rest.starts_with("<!--")) {
      i = skip_past(i + 4, "-->");
    } else if (rest.starts_with("<![CDATA[")) {
      i = skip_past(i + 9, "]]>");
    } else if (rest.starts_with("<?")) {
      i = skip_past(i + 2, "?>");
    } else if (rest.starts_with("<!")) {
      i = skip_past(i + 2, ">");
    } else if (rest.starts_with("</")) {
      depth = std::max(depth - 1, 0);
      i = skip_past(i + 2, ">");
    } else {
      // A start tag: to its '>' outside quotes; "/>" closes it at once.
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < xml.size(); ++j) {
        const char c = xml[j];
        if (quote != 0) {
          if (c == quote) quote = 0;
        } else if (c == '"' || c == '\'') {
          quote = c;
        } else if (c == '>') {
          break;
        }
      }
      const bool empty_element = j < xml.size() && xml[j - 1] == '/';
      if (!empty_element) deepest = std::max(deepest, ++depth);
      i = j;
    }
  }
  return deepest;
}

// The byte offset of the first byte of `text` that is not part of well-formed UTF-8 (or is
// a NUL), or npos. TinyXML 2.6 trusts a UTF-8 lead byte's length: on a stray 0x80 or a
// sequence cut short it read past the end of its buffer (a heap-buffer-overflow found by
// fuzz/urdf_loader_fuzzer.cc), so the text is checked before urdfdom sees it. XML is UTF-8
// unless it declares otherwise, and URDF files are.
std::size_t FirstInvalidUtf8(std::string_view text) {
  std::size_t i = 0;
  while (i < text.size()) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte == 0) return i;
    // The sequence length from the lead byte, and the range of its second byte (which rules
    // out overlong forms, surrogates and code points beyond U+10FFFF).
    std::size_t length = 1;
    unsigned char low = 0x80, high = 0xBF;
    if (byte < 0x80) {
      length = 1;
    } else if (byte >= 0xC2 && byte <= 0xDF) {
      length = 2;
    } else if (byte >= 0xE0 && byte <= 0xEF) {
      length = 3;
      if (byte == 0xE0) low = 0xA0;
      if (byte == 0xED) high = 0x9F;
    } else if (byte >= 0xF0 && byte <= 0xF4) {
      length = 4;
      if (byte == 0xF0) low = 0x90;
      if (byte == 0xF4) high = 0x8F;
    } else {
      return i;
    }
    if (i + length > text.size()) return i;
    for (std::size_t k = 1; k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      const unsigned char lo = k == 1 ? low : 0x80, hi = k == 1 ? high : 0xBF;
      if (next < lo || next > hi) return i;
    }
    i += length;
  }
  return std::string_view::npos;
}

// The joint graph of `xml` as its <joint> elements give it (parent link, child link), read
// before urdfdom sees the file: a joint whose child is its own parent, or a closed chain of
// parents, makes urdfdom 3.0 link its links in a cycle of shared pointers and then fail
// ("no root link"), and it frees nothing of it (3 kB leaked per file, found by
// fuzz/urdf_loader_fuzzer.cc on a joint with parent and child "carriage"). Any directed cycle
// of parent -> child edges does it, also through a link with a second parent when urdfdom
// then fails on something else. Returns the message for such a graph, or empty.
std::string JointGraphCycle(const std::string& xml) {
  // Read with urdfdom's own XML parser (TinyXML 2.6), walking the elements urdfdom walks
  // (robot, its joint children, their parent and child), so that both see the same graph
  // whatever the file hides in comments, CDATA, declarations or odd attributes. A file TinyXML
  // cannot parse has no graph: urdfdom refuses it before linking anything.
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error()) return {};
  const TiXmlElement* robot = document.FirstChildElement("robot");
  if (robot == nullptr) return {};
  std::map<std::string, std::vector<std::string>> children;  // parent link -> child links
  for (const TiXmlElement* joint = robot->FirstChildElement("joint"); joint != nullptr;
       joint = joint->NextSiblingElement("joint")) {
    const auto link_of = [&](const char* element) -> std::string {
      const TiXmlElement* e = joint->FirstChildElement(element);
      const char* link = e == nullptr ? nullptr : e->Attribute("link");
      return link == nullptr ? std::string() : std::string(link);
    };
    const char* name_attribute = joint->Attribute("name");
    const std::string name = name_attribute == nullptr ? "" : name_attribute;
    const std::string parent = link_of("parent"), child = link_of("child");
    if (!parent.empty() && parent == child) {
      return "joint '" + name + "': its child link '" + child + "' is its parent";
    }
    if (!parent.empty() && !child.empty()) children[parent].push_back(child);
  }
  // Depth-first, with an explicit stack (a file may chain 10^5 joints): a link met again while
  // it is still on the path closes a cycle.
  enum class Mark { kOnPath, kDone };
  std::map<std::string, Mark> mark;
  for (const auto& start : children) {
    if (mark.count(start.first)) continue;
    std::vector<std::pair<std::string, std::size_t>> path = {{start.first, 0}};
    mark[start.first] = Mark::kOnPath;
    while (!path.empty()) {
      auto& [link, next] = path.back();
      const auto found = children.find(link);
      if (found == children.end() || next >= found->second.size()) {
        mark[link] = Mark::kDone;
        path.pop_back();
        continue;
      }
      const std::string child = found->second[next++];
      const auto seen = mark.find(child);
      if (seen != mark.end() && seen->second == Mark::kOnPath) {
        return "link '" + child + "' is its own ancestor: the joints close a chain";
      }
      if (seen == mark.end()) {
        mark[child] = Mark::kOnPath;
        path.emplace_back(child, 0);
      }
    }
  }
  return {};
}

// urdfdom links a tree with shared pointers both ways (a link holds its children, a child
// its parent joint), and a closed chain it accepted is a cycle that never frees: cut every
// link's edges when done, on every path out.
struct CutLinkEdges {
  urdf::ModelInterfaceSharedPtr model;
  ~CutLinkEdges() {
    if (!model) return;
    for (auto& entry : model->links_) {
      entry.second->child_links.clear();
      entry.second->child_joints.clear();
      entry.second->parent_joint.reset();
    }
  }
};

}  // namespace

RobotModel ParseUrdf(const std::string& xml_text, const std::string& source_name) {
  if (const std::size_t bad = FirstInvalidUtf8(xml_text); bad != std::string_view::npos) {
    throw UrdfError(source_name, "",
                    "not a valid URDF: byte " + std::to_string(bad) +
                        (xml_text[bad] == '\0' ? " is a NUL" : " is not UTF-8"));
  }
  if (const int depth = MaxElementDepth(xml_text); depth > kMaxElementDepth) {
    throw UrdfError(source_name, "",
                    "not a valid URDF: elements nested " + std::to_string(depth) +
                        " deep; a URDF nests a few levels, this reader takes " +
                        std::to_string(kMaxElementDepth));
  }
  if (const std::string cycle = JointGraphCycle(xml_text); !cycle.empty()) {
    throw UrdfError(source_name, "", "not a valid URDF: " + cycle + " (a URDF is a tree)");
  }
  urdf::ModelInterfaceSharedPtr urdf_model;
  std::string urdf_error;
  {
    const std::lock_guard<std::mutex> lock(ParserMutex());
    CapturingHandler handler;
    console_bridge::useOutputHandler(&handler);
    try {
      urdf_model = urdf::parseURDF(xml_text);
    } catch (const std::exception& e) {
      handler.first_error = e.what();
      urdf_model.reset();
    }
    console_bridge::restorePreviousOutputHandler();
    urdf_error = handler.first_error;
  }
  // urdfdom may log an error and still return a model: for <mass value="nan"/> it logs "mass
  // [nan] is not a float" and leaves the mass 0 (found in the bad-input matrix,
  // tests/cli/bad_input_matrix_test.cc). A logged error rejects the file either way.
  const CutLinkEdges cut{urdf_model};
  if (!urdf_model || !urdf_error.empty()) {
    throw UrdfError(source_name, "",
                    "not a valid URDF: " +
                        (urdf_error.empty() ? std::string("urdfdom rejected it") : urdf_error));
  }
  // Builder::AddChildren recurses once per link of a chain and looks each link up among those
  // before it: a bound keeps both small (a file of 10^5 fixed links would overflow the stack).
  if (urdf_model->links_.size() > kMaxLinks) {
    throw UrdfError(source_name, "",
                    std::to_string(urdf_model->links_.size()) + " links: at most " +
                        std::to_string(kMaxLinks) + " are taken (a robot arm has tens)");
  }
  const urdf::LinkConstSharedPtr root = urdf_model->getRoot();
  if (!root) throw UrdfError(source_name, "", "not a valid URDF: no root link");
  RobotModel model = MakeEmptyTree(urdf_model->getName(), root->name);
  model.source = source_name;
  Builder builder{source_name, model};
  builder.AddChildren(*root, 0);
  if (model.bodies.empty()) {
    throw UrdfError(source_name, "", "no moving joint (revolute, continuous or prismatic)");
  }
  FinishModel(model);
  return model;
}

}  // namespace finemotion::control
