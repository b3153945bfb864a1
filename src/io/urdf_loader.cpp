// Reading the robot from a URDF through urdfdom. Every check names the file, the link or joint
// and the value, so that a user can fix the file from the message alone.
#include "biped7/io/urdf_loader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <cstdio>
#include <fstream>
#include <initializer_list>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include "biped7/core/error.hpp"
#include "biped7/io/input_file.hpp"

namespace biped7 {
namespace {

// Tolerance for "zero" in a URDF's decimal numbers (y coordinates, axis components, rotations).
constexpr double zero_tolerance = 1e-9;

// The ranges a link's numbers must lie in: wide for any walking robot, narrow enough that the
// dynamics of a gait (masses times lengths squared times accelerations, g up to 1000 m/s^2)
// stay far inside double precision, so that no result can overflow to inf or nan.
constexpr double max_link_mass = 1e6;       // [kg]
constexpr double max_pitch_inertia = 1e6;   // [kg m^2]
constexpr double max_offset = 100;          // any joint origin or centre of mass coordinate [m]

std::string mass_range_text() { return "must be positive, finite and at most " + format_value(max_link_mass) + " kg"; }

// urdfdom reports why it rejects a file through console_bridge, on standard error. Collect those
// lines instead, so that the reason becomes part of one biped7::Error line.
class CollectingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

// How deep the XML's elements nest, counted without parsing: the XML parser behind urdfdom
// recurses once per level, so a document nested tens of thousands deep would exhaust the stack.
// Comments, CDATA, processing instructions, declarations and quoted attribute values are
// skipped; an unterminated one ends the scan (the parser reports it).
std::size_t element_depth(const std::string& xml) {
  std::size_t depth = 0, deepest = 0;
  const auto skip_past = [&](std::size_t from, const char* end) {
    const std::size_t at = xml.find(end, from);
    return at == std::string::npos ? xml.size() : at + std::strlen(end);
  };
  for (std::size_t i = 0; i < xml.size();) {
    if (xml[i] != '<') {
      ++i;
      continue;
    }
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_past(i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_past(i + 9, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0) {
      i = skip_past(i + 2, "?>");
    } else if (xml.compare(i, 2, "<!") == 0) {
      i = skip_past(i + 2, ">");
    } else if (xml.compare(i, 2, "</") == 0) {
      if (depth > 0) --depth;
      i = skip_past(i + 2, ">");
    } else {
      // A start tag: to its '>', past quoted values; "/>" closes it at once.
      std::size_t j = i + 1;
      char quote = 0;
      for (; j < xml.size(); ++j) {
        if (quote) {
          if (xml[j] == quote) quote = 0;
        } else if (xml[j] == '"' || xml[j] == '\'') {
          quote = xml[j];
        } else if (xml[j] == '>') {
          break;
        }
      }
      if (j >= xml.size()) break;
      if (xml[j - 1] != '/') deepest = std::max(deepest, ++depth);
      i = j + 1;
    }
  }
  return deepest;
}

// The text of attribute `name` in the start tag `tag` ("" when it has none).
std::string attribute(const std::string& tag, const std::string& name) {
  for (std::size_t at = tag.find(name); at != std::string::npos; at = tag.find(name, at + 1)) {
    if (at == 0 || !std::isspace(static_cast<unsigned char>(tag[at - 1]))) continue;
    std::size_t i = at + name.size();
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    if (i >= tag.size() || tag[i] != '=') continue;
    ++i;
    while (i < tag.size() && std::isspace(static_cast<unsigned char>(tag[i]))) ++i;
    if (i >= tag.size() || (tag[i] != '"' && tag[i] != '\'')) continue;
    const std::size_t end = tag.find(tag[i], i + 1);
    return end == std::string::npos ? std::string() : tag.substr(i + 1, end - i - 1);
  }
  return "";
}

// The start tags `<element ...>` of `xml` (comments left out), each with the text up to its
// closing tag (empty for a tag closed by "/>").
struct Element {
  std::string tag, body;
};
std::vector<Element> elements(const std::string& xml, const std::string& element) {
  std::string text;  // xml without its comments, which may hold any tag
  for (std::size_t i = 0; i < xml.size();) {
    const std::size_t open = xml.find("<!--", i);
    text.append(xml, i, open == std::string::npos ? std::string::npos : open - i);
    if (open == std::string::npos) break;
    const std::size_t close = xml.find("-->", open + 4);
    i = close == std::string::npos ? xml.size() : close + 3;
  }
  std::vector<Element> found;
  const std::string start = "<" + element, end = "</" + element + ">";
  for (std::size_t at = text.find(start); at != std::string::npos; at = text.find(start, at + 1)) {
    const std::size_t after = at + start.size();
    if (after >= text.size() || !(std::isspace(static_cast<unsigned char>(text[after])) || text[after] == '>' ||
                                  text[after] == '/'))
      continue;
    const std::size_t tag_end = text.find('>', at);
    if (tag_end == std::string::npos) break;
    Element e{text.substr(at, tag_end - at), ""};
    // Without its closing tag the body stays empty (urdfdom refuses such a file), so that the
    // bodies of many unclosed tags cannot add up to the square of the file's size.
    const std::size_t close = text[tag_end - 1] == '/' ? std::string::npos : text.find(end, tag_end);
    if (close != std::string::npos) e.body = text.substr(tag_end, close - tag_end);
    found.push_back(std::move(e));
  }
  return found;
}

// An attribute's text as the XML parser reads it: the character references (&#95;, &#x5f;)
// and the five named entities replaced by their characters (others are left as written).
std::string xml_text(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); ++i) {
    const std::size_t semicolon = raw[i] == '&' ? raw.find(';', i) : std::string::npos;
    if (semicolon == std::string::npos || semicolon - i > 10) {
      out += raw[i];
      continue;
    }
    const std::string name = raw.substr(i + 1, semicolon - i - 1);
    static const std::map<std::string, char> named = {
        {"amp", '&'}, {"lt", '<'}, {"gt", '>'}, {"quot", '"'}, {"apos", '\''}};
    unsigned long code = 0;
    char* end = nullptr;
    if (const auto it = named.find(name); it != named.end()) {
      out += it->second;
    } else if (name.size() > 1 && name[0] == '#' &&
               (code = std::strtoul(name.c_str() + (name[1] == 'x' ? 2 : 1), &end, name[1] == 'x' ? 16 : 10),
                end && *end == '\0' && code > 0 && code < 0x80)) {
      out += static_cast<char>(code);  // ASCII is all a link name of biped7 may hold
    } else {
      out += raw.substr(i, semicolon - i + 1);
    }
    i = semicolon;
  }
  return out;
}

// True when `text` holds exactly `count` finite decimal numbers, separated by white space.
bool finite_numbers(const std::string& text, int count) {
  const char* p = text.c_str();
  for (int n = 0; n < count; ++n) {
    char* end = nullptr;
    const double v = std::strtod(p, &end);
    if (end == p || !std::isfinite(v)) return false;
    p = end;
  }
  while (std::isspace(static_cast<unsigned char>(*p))) ++p;
  return *p == '\0';
}

// urdfdom reads a number it cannot parse ("nan", "inf", "heavy") as 0, or drops the element
// around it, without a word, so that the message would say "mass = 0 kg" of a file that says
// "nan". The numbers of every link's and joint's <mass>, <origin>, <inertia>, <axis> and
// <limit> are checked here, so that the message says what the file says.
void check_number_texts(const std::string& xml, const std::string& source) {
  struct Attribute {
    const char* name;
    int count;
  };
  struct Numbers {
    const char* element;
    std::initializer_list<Attribute> attributes;
  };
  static const Numbers numbers[] = {
      {"origin", {{"xyz", 3}, {"rpy", 3}}},
      {"axis", {{"xyz", 3}}},
      {"inertia", {{"ixx", 1}, {"ixy", 1}, {"ixz", 1}, {"iyy", 1}, {"iyz", 1}, {"izz", 1}}},
      {"limit", {{"lower", 1}, {"upper", 1}, {"effort", 1}, {"velocity", 1}}}};
  for (const char* kind : {"link", "joint"}) {
    for (const Element& owner : elements(xml, kind)) {
      const std::string name = xml_text(attribute(owner.tag, "name"));
      const std::string who = std::string(kind) + " '" + name + "'";
      if (std::string(kind) == "link")
        for (const Element& mass : elements(owner.body, "mass")) {
          const std::string value = xml_text(attribute(mass.tag, "value"));
          if (!finite_numbers(value, 1))
            throw Error("link " + name + " mass", value,
                        source + ": " + who + ": mass = " + (value.empty() ? "missing" : value) + " kg, " +
                            mass_range_text());
        }
      for (const Numbers& n : numbers)  // each kind of element found once in the body
        for (const Element& e : elements(owner.body, n.element))
          for (const Attribute& a : n.attributes) {
            const std::string value = xml_text(attribute(e.tag, a.name));
            if (value.empty() || finite_numbers(value, a.count)) continue;  // absent: urdfdom's default
            throw Error(std::string(kind) + " " + name + " " + n.element + " " + a.name, value,
                        source + ": " + who + ": <" + n.element + " " + a.name + "=\"" + value + "\"> must be " +
                            (a.count == 1 ? std::string("a finite number") : std::to_string(a.count) + " finite numbers"));
          }
    }
  }
}

// The tree the joints make of the links, checked before urdfdom builds it: a joint from a link
// to itself, a link that hangs from two joints, a loop of joints, or a link that hangs from no
// joint (a joint left out) would each get urdfdom's terse "two root links" or none, and make it
// build a cycle of shared pointers that is never freed (found by fuzz_urdf).
void check_joint_tree(const std::string& xml, const std::string& source) {
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child -> (joint, parent)
  for (const Element& joint : elements(xml, "joint")) {
    const std::string name = attribute(joint.tag, "name");
    // The first <parent> and <child>, the ones urdfdom reads.
    const std::vector<Element> parents = elements(joint.body, "parent"), children = elements(joint.body, "child");
    const std::string parent = parents.empty() ? "" : xml_text(attribute(parents.front().tag, "link"));
    const std::string child = children.empty() ? "" : xml_text(attribute(children.front().tag, "link"));
    if (parent.empty() || child.empty()) continue;  // urdfdom names what is missing
    if (parent == child)
      throw Error("joint " + name, parent,
                  source + ": joint '" + name + "' joins link '" + parent + "' to itself: a joint joins two links");
    const auto [it, first] = parent_of.emplace(child, std::make_pair(name, parent));
    if (!first)
      throw Error("link " + child, name,
                  source + ": link '" + child + "' hangs from two joints, '" + it->second.first + "' and '" + name +
                      "': every link but the root hangs from one");
  }
  // A loop: walking up from a link comes back to a link of the same walk. Each link is walked
  // through once (`reached` keeps which walk reached it), so a long chain costs its length.
  std::map<std::string, std::size_t> reached;
  std::size_t walk = 0;
  for (const auto& start : parent_of) {
    ++walk;
    for (auto at = parent_of.find(start.first); at != parent_of.end(); at = parent_of.find(at->second.second)) {
      const auto [seen, first] = reached.emplace(at->first, walk);
      if (first) continue;
      if (seen->second == walk)
        throw Error("joint " + at->second.first, at->first,
                    source + ": joint '" + at->second.first + "' closes a loop of links through '" + at->first +
                        "': the joints must make a tree");
      break;  // joined an earlier walk, which ended without a loop
    }
  }
  std::vector<std::string> roots;
  for (const Element& link : elements(xml, "link")) {
    const std::string name = xml_text(attribute(link.tag, "name"));
    if (!name.empty() && parent_of.count(name) == 0) roots.push_back(name);
  }
  if (roots.size() > 1) {
    std::string names;
    for (const std::string& r : roots) names += (names.empty() ? "'" : ", '") + r + "'";
    throw Error("joints", names,
                source + ": links " + names + " hang from no joint: a joint is missing (every link but the " +
                    "root 'torso' is the child of one)");
  }
}

urdf::ModelInterfaceSharedPtr parse_with_urdfdom(const std::string& xml, std::string& reason) {
  // console_bridge's handler is process-global: serialise the swap.
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  CollectingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  console_bridge::restorePreviousOutputHandler();
  reason = handler.first_error;
  return model;
}

std::string vector_text(const urdf::Vector3& v) {
  return "(" + format_value(v.x) + " " + format_value(v.y) + " " + format_value(v.z) + ")";
}

bool is_zero(double v) { return std::abs(v) <= zero_tolerance; }

bool within_offset(double v) { return std::abs(v) <= max_offset; }  // false for nan

bool is_identity(const urdf::Rotation& r) {
  double roll = 0, pitch = 0, yaw = 0;
  r.getRPY(roll, pitch, yaw);
  return is_zero(roll) && is_zero(pitch) && is_zero(yaw);
}

// Roll, pitch, yaw as the file gave them: urdfdom stores a quaternion, so round to 12 digits to
// drop the conversion's last-bit noise.
std::string rpy_text(const urdf::Rotation& r) {
  double rpy[3] = {0, 0, 0};
  r.getRPY(rpy[0], rpy[1], rpy[2]);
  std::string text = "(";
  for (int i = 0; i < 3; ++i) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.12g", is_zero(rpy[i]) ? 0.0 : rpy[i]);
    text += (i ? " " : "") + std::string(buffer);
  }
  return text + ")";
}

// The pitch inertia I_yy about the centre of mass in the link frame: the URDF gives the tensor in
// the inertial frame, rotated by `origin`, so take the yy entry of R I Rᵀ.
double pitch_inertia(const urdf::Inertial& inertial) {
  const urdf::Rotation& q = inertial.origin.rotation;
  // Row y of the rotation matrix of the unit quaternion (x, y, z, w).
  const double r10 = 2 * (q.x * q.y + q.z * q.w);
  const double r11 = 1 - 2 * (q.x * q.x + q.z * q.z);
  const double r12 = 2 * (q.y * q.z - q.x * q.w);
  const double i[3][3] = {{inertial.ixx, inertial.ixy, inertial.ixz},
                          {inertial.ixy, inertial.iyy, inertial.iyz},
                          {inertial.ixz, inertial.iyz, inertial.izz}};
  const double r[3] = {r10, r11, r12};
  double yy = 0;
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) yy += r[a] * i[a][b] * r[b];
  return yy;
}

class Loader {
 public:
  Loader(const urdf::ModelInterface& urdf_model, std::string source)
      : urdf_(urdf_model), source_(std::move(source)) {}

  Model load() {
    Model model;
    model.name = urdf_.getName();
    model.source = source_;
    const urdf::LinkConstSharedPtr root = urdf_.getRoot();
    if (!root || root->name != "torso")
      fail("root link", root ? root->name : "(none)",
           "root link = " + (root ? root->name : std::string("(none)")) +
               ", must be 'torso' (the hip-centred torso frame of docs/conventions.md)");
    check_joint_set();
    model.torso = inertia_of("torso");
    model.torso_length = torso_length();
    for (Side side : {Side::left, Side::right}) model.leg(side) = leg(side);
    return model;
  }

 private:
  [[noreturn]] void fail(const std::string& parameter, const std::string& value,
                         const std::string& message) const {
    throw Error(parameter, value, source_ + ": " + message);
  }

  // Every movable joint must be one of the six; fixed joints may only carry massless frames.
  void check_joint_set() const {
    // Missing joints first: a renamed joint is then reported by the name that is missing.
    for (const char* name : joint_names)
      if (!urdf_.getJoint(name))
        fail(std::string("joint ") + name, "missing",
             std::string("missing joint '") + name + "': biped7 needs the six revolute joints "
             "left_hip, left_knee, left_ankle, right_hip, right_knee, right_ankle");
    std::set<std::string> expected(joint_names.begin(), joint_names.end());
    for (const auto& [name, joint] : urdf_.joints_) {
      if (joint->type == urdf::Joint::FIXED) {
        const urdf::LinkConstSharedPtr child = urdf_.getLink(joint->child_link_name);
        if (child && child->inertial)
          fail("joint " + name, "fixed",
               "joint '" + name + "' is fixed to link '" + child->name +
                   "', which has an <inertial>: biped7 models exactly seven bodies, so fixed "
                   "links must be massless frames");
        continue;
      }
      if (expected.count(name) == 0)
        fail("joint " + name, name,
             "extra joint '" + name + "': biped7 has exactly the six movable joints "
             "left_hip, left_knee, left_ankle, right_hip, right_knee, right_ankle");
    }
  }

  // A joint of the six: revolute about +y from `parent` to `child`, origin in the sagittal plane
  // and unrotated. Returns its origin (x, z) in the parent frame.
  Vector2d movable_joint(const std::string& name, const std::string& parent,
                         const std::string& child, JointLimits& limits) const {
    const urdf::JointConstSharedPtr joint = urdf_.getJoint(name);
    if (joint->type != urdf::Joint::REVOLUTE)
      fail("joint " + name, type_name(joint->type),
           "joint '" + name + "': type = " + type_name(joint->type) + ", must be revolute");
    const urdf::Vector3& a = joint->axis;
    if (!(is_zero(a.x) && is_zero(a.z) && std::abs(a.y - 1) <= zero_tolerance))
      fail("joint " + name + " axis", vector_text(a),
           "joint '" + name + "': axis = " + vector_text(a) +
               ", must be (0 1 0): every joint of the planar biped turns about +y");
    if (joint->parent_link_name != parent || joint->child_link_name != child)
      fail("joint " + name, joint->parent_link_name + " -> " + joint->child_link_name,
           "joint '" + name + "' joins '" + joint->parent_link_name + "' to '" +
               joint->child_link_name + "', must join '" + parent + "' to '" + child + "'");
    const Vector2d origin = planar_origin("joint '" + name + "'", "joint " + name,
                                          joint->parent_to_joint_origin_transform);
    if (joint->limits) {
      limits.lower = joint->limits->lower;
      limits.upper = joint->limits->upper;
      if (joint->limits->effort > 0) limits.effort = joint->limits->effort;
      if (joint->limits->velocity > 0) limits.velocity = joint->limits->velocity;
      if (!(limits.lower <= limits.upper))
        fail("joint " + name + " limit", format_value(limits.lower),
             "joint '" + name + "': limit lower = " + format_value(limits.lower) +
                 " rad must not exceed upper = " + format_value(limits.upper) + " rad");
    }
    return origin;
  }

  // A pose that must lie in the sagittal plane (y = 0) without rotation.
  Vector2d planar_origin(const std::string& what, const std::string& parameter,
                         const urdf::Pose& pose) const {
    if (!is_zero(pose.position.y))
      fail(parameter + " origin", vector_text(pose.position),
           what + ": origin xyz = " + vector_text(pose.position) +
               " is off the sagittal plane: y must be 0");
    if (!is_identity(pose.rotation))
      fail(parameter + " origin", rpy_text(pose.rotation),
           what + ": origin rpy = " + rpy_text(pose.rotation) +
               " must be (0 0 0): joint frames stay parallel to the torso at zero angles");
    if (!(within_offset(pose.position.x) && within_offset(pose.position.z)))
      fail(parameter + " origin", vector_text(pose.position),
           what + ": origin xyz = " + vector_text(pose.position) + " must be finite and within " +
               format_value(max_offset) + " m of its parent's origin");
    return {pose.position.x, pose.position.z};
  }

  LinkInertia inertia_of(const std::string& link_name) const {
    const urdf::LinkConstSharedPtr link = urdf_.getLink(link_name);
    if (!link) fail("link " + link_name, "missing", "missing link '" + link_name + "'");
    if (!link->inertial)
      fail("link " + link_name, "no <inertial>",
           "link '" + link_name + "' has no <inertial>: every one of the seven links needs its "
           "mass, centre of mass and inertia");
    const urdf::Inertial& in = *link->inertial;
    if (!(in.mass > 0 && in.mass <= max_link_mass))
      fail("link " + link_name + " mass", format_value(in.mass),
           "link '" + link_name + "': mass = " + format_value(in.mass) + " kg, " + mass_range_text());
    const double iyy = pitch_inertia(in);
    if (!(iyy > 0 && iyy <= max_pitch_inertia))
      fail("link " + link_name + " inertia", format_value(iyy),
           "link '" + link_name + "': pitch inertia iyy = " + format_value(iyy) +
               " kg m^2, must be positive, finite and at most " + format_value(max_pitch_inertia) + " kg m^2");
    const urdf::Vector3& c = in.origin.position;
    if (!is_zero(c.y))
      fail("link " + link_name + " centre of mass", vector_text(c),
           "link '" + link_name + "': centre of mass xyz = " + vector_text(c) +
               " is off the sagittal plane: y must be 0");
    if (!(within_offset(c.x) && within_offset(c.z)))
      fail("link " + link_name + " centre of mass", vector_text(c),
           "link '" + link_name + "': centre of mass xyz = " + vector_text(c) + " must be finite and within " +
               format_value(max_offset) + " m of the link's origin");
    LinkInertia result;
    result.mass = in.mass;
    result.com = Vector2d(c.x, c.z);
    result.inertia = iyy;
    return result;
  }

  // A contact frame: link `<side>_<point>` on a fixed joint to `<side>_foot`.
  Vector2d contact_point(Side side, const char* point) const {
    const std::string foot = std::string(side_name(side)) + "_foot";
    const std::string name = std::string(side_name(side)) + "_" + point;
    for (const auto& [joint_name, joint] : urdf_.joints_) {
      if (joint->child_link_name != name) continue;
      if (joint->type != urdf::Joint::FIXED || joint->parent_link_name != foot)
        fail("contact frame " + name, joint_name,
             "contact frame '" + name + "' must hang from '" + foot +
                 "' on a fixed joint (joint '" + joint_name + "' is not that)");
      return planar_origin("contact frame '" + name + "'", "contact frame " + name,
                           joint->parent_to_joint_origin_transform);
    }
    fail("contact frame " + name, "missing",
         "missing contact frame '" + name + "': each foot needs <side>_heel, <side>_toe and "
         "<side>_sole on fixed joints to <side>_foot");
  }

  Leg leg(Side side) const {
    const std::string s = side_name(side);
    Leg leg;
    leg.hip_origin = movable_joint(s + "_hip", "torso", s + "_thigh", leg.limits[0]);
    leg.knee_origin = movable_joint(s + "_knee", s + "_thigh", s + "_shank", leg.limits[1]);
    leg.ankle_origin = movable_joint(s + "_ankle", s + "_shank", s + "_foot", leg.limits[2]);
    if (!(leg.knee_origin.norm() > 0))
      fail("joint " + s + "_knee origin", "0", "joint '" + s + "_knee': origin is at the hip, "
           "so the thigh has zero length");
    if (!(leg.ankle_origin.norm() > 0))
      fail("joint " + s + "_ankle origin", "0", "joint '" + s + "_ankle': origin is at the knee, "
           "so the shank has zero length");
    leg.thigh = inertia_of(s + "_thigh");
    leg.shank = inertia_of(s + "_shank");
    leg.foot = inertia_of(s + "_foot");
    leg.heel = contact_point(side, "heel");
    leg.toe = contact_point(side, "toe");
    leg.sole = contact_point(side, "sole");
    leg.update_ik_constants();
    if (!(leg.heel.x() < leg.toe.x()))
      fail("contact frame " + s + "_heel", format_value(leg.heel.x()),
           "contact frame '" + s + "_heel' at x = " + format_value(leg.heel.x()) +
               " m must be behind '" + s + "_toe' at x = " + format_value(leg.toe.x()) + " m");
    return leg;
  }

  // The torso's length, for drawing: the top of its first visual cylinder or box.
  double torso_length() const {
    const urdf::LinkConstSharedPtr torso = urdf_.getLink("torso");
    if (!torso->visual || !torso->visual->geometry) return 0;
    const urdf::Pose& origin = torso->visual->origin;
    const urdf::Geometry& g = *torso->visual->geometry;
    if (g.type == urdf::Geometry::CYLINDER)
      return origin.position.z + static_cast<const urdf::Cylinder&>(g).length / 2;
    if (g.type == urdf::Geometry::BOX)
      return origin.position.z + static_cast<const urdf::Box&>(g).dim.z / 2;
    return 0;
  }

  static std::string type_name(int type) {
    switch (type) {
      case urdf::Joint::REVOLUTE: return "revolute";
      case urdf::Joint::CONTINUOUS: return "continuous";
      case urdf::Joint::PRISMATIC: return "prismatic";
      case urdf::Joint::FLOATING: return "floating";
      case urdf::Joint::PLANAR: return "planar";
      case urdf::Joint::FIXED: return "fixed";
      default: return "unknown";
    }
  }

  const urdf::ModelInterface& urdf_;
  std::string source_;
};

}  // namespace

Model parse_model(const std::string& urdf_xml, const std::string& source) {
  if (urdf_xml.size() > max_input_bytes)
    throw Error(source, "too large",
                source + " is larger than an input may be (" + std::to_string(max_input_bytes >> 20) + " MiB)");
  const std::size_t depth = element_depth(urdf_xml);
  if (depth > max_urdf_depth)
    throw Error(source, "nested " + std::to_string(depth) + " deep",
                source + ": not a robot description: its elements nest " + std::to_string(depth) +
                    " deep, more than the " + std::to_string(max_urdf_depth) + " a URDF may have");
  check_number_texts(urdf_xml, source);
  check_joint_tree(urdf_xml, source);
  std::string reason;
  const urdf::ModelInterfaceSharedPtr urdf_model = parse_with_urdfdom(urdf_xml, reason);
  if (!urdf_model) {
    // tinyxml2's word for a text without any XML element (an empty file, YAML, plain text).
    if (reason == "Error document empty.") reason = "it holds no XML element (is it a URDF at all?)";
    throw Error(source, "not URDF",
                source + ": not a valid URDF file" + (reason.empty() ? "" : ": " + reason));
  }
  return Loader(*urdf_model, source).load();
}

Model load_model(const std::string& path) {
  return parse_model(read_input_file(path, "--urdf"), path);
}

std::string default_urdf_path() {
  if (std::ifstream(BIPED7_SOURCE_URDF).good()) return BIPED7_SOURCE_URDF;
  return BIPED7_INSTALLED_URDF;
}

}  // namespace biped7
