// tests/support/vtk_xml.hpp — a VTK XML file (.vtp, .pvd) read back by libxml2, a parser that
// shares nothing with swelldem's writer: the tests check the parsed tree's structure, counts and
// numbers, not the text the writer meant to produce. Anything missing or malformed throws
// std::runtime_error (the test then fails, naming it).
#pragma once

#include <libxml/parser.h>
#include <libxml/tree.h>

#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace swelldem::test {

class XmlTree {
 public:
  explicit XmlTree(const std::string& text)
      : doc_(xmlReadMemory(text.data(), static_cast<int>(text.size()), "vtk.xml", nullptr, XML_PARSE_NONET),
             xmlFreeDoc) {
    if (!doc_) throw std::runtime_error("not well-formed XML");
  }
  xmlNodePtr root() const { return xmlDocGetRootElement(doc_.get()); }

 private:
  std::unique_ptr<xmlDoc, void (*)(xmlDocPtr)> doc_;
};

inline std::string element_name(xmlNodePtr n) { return reinterpret_cast<const char*>(n->name); }

// The child elements of n called `name`, in document order.
inline std::vector<xmlNodePtr> elements(xmlNodePtr n, const std::string& name) {
  std::vector<xmlNodePtr> out;
  for (xmlNodePtr c = n->children; c; c = c->next)
    if (c->type == XML_ELEMENT_NODE && element_name(c) == name) out.push_back(c);
  return out;
}

// The one child element of n called `name`.
inline xmlNodePtr element(xmlNodePtr n, const std::string& name) {
  const auto all = elements(n, name);
  if (all.size() != 1) throw std::runtime_error("<" + element_name(n) + "> has " + std::to_string(all.size()) + " <" + name + ">");
  return all.front();
}

inline bool has_attribute(xmlNodePtr n, const std::string& name) {
  return xmlHasProp(n, reinterpret_cast<const xmlChar*>(name.c_str())) != nullptr;
}

inline std::string attribute(xmlNodePtr n, const std::string& name) {
  xmlChar* v = xmlGetProp(n, reinterpret_cast<const xmlChar*>(name.c_str()));
  if (!v) throw std::runtime_error("<" + element_name(n) + "> has no attribute " + name);
  std::string s(reinterpret_cast<const char*>(v));
  xmlFree(v);
  return s;
}

// The numbers of an element's text (whitespace-separated); anything else throws.
inline std::vector<double> numbers(xmlNodePtr n) {
  xmlChar* t = xmlNodeGetContent(n);
  std::istringstream in(t ? reinterpret_cast<const char*>(t) : "");
  xmlFree(t);
  std::vector<double> v;
  for (std::string word; in >> word;) {
    std::size_t used = 0;
    v.push_back(std::stod(word, &used));
    if (used != word.size()) throw std::runtime_error("not a number: " + word);
  }
  return v;
}

// The values of the DataArray called `name` in `section` (PointData, CellData, FieldData, Verts, ...).
inline std::vector<double> data_array(xmlNodePtr section, const std::string& name) {
  for (xmlNodePtr a : elements(section, "DataArray"))
    if (has_attribute(a, "Name") && attribute(a, "Name") == name) return numbers(a);
  throw std::runtime_error("<" + element_name(section) + "> has no DataArray " + name);
}

// A .vtp file's one Piece.
inline xmlNodePtr vtp_piece(const XmlTree& t) {
  if (element_name(t.root()) != "VTKFile" || attribute(t.root(), "type") != "PolyData")
    throw std::runtime_error("not a VTKFile of type PolyData");
  return element(element(t.root(), "PolyData"), "Piece");
}

}  // namespace swelldem::test
