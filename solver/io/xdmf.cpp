#include "io/xdmf.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

#include "io/snapshot.hpp"

namespace inchm::io {

namespace {

namespace fs = std::filesystem;

/// Escape text for XML attribute values and element content alike.
std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// Shortest text that reads back as exactly @p value, so times round-trip.
std::string format_time(double value) {
  std::array<char, 32> buffer{};
  const auto [end, ec] = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  return ec == std::errc{} ? std::string(buffer.data(), end) : std::string("0");
}

/// `<DataItem ...>file.h5:/name</DataItem>` for a whole dataset.
std::string hdf_item(const std::string& h5_file, const std::string& dataset, const std::string& dimensions,
                     const char* number_type, int precision) {
  return "<DataItem Dimensions=\"" + dimensions + "\" NumberType=\"" + number_type + "\" Precision=\"" +
         std::to_string(precision) + "\" Format=\"HDF\">" + xml_escape(h5_file) + ":/" + xml_escape(dataset) +
         "</DataItem>";
}

/// The XDMF attribute type of a field with @p components components (checked: 1 to 3).
const char* attribute_type(int components) {
  switch (components) {
    case 1:
      return "Scalar";
    case 2:
      return "Vector";
    default:
      return "Matrix";  // 3: xx, yy, xy; not "Vector", which ParaView would make the active vectors
  }
}

void check_fields(const XdmfEntry& entry, const fs::path& xdmf_file) {
  for (const auto& f : entry.fields) {
    if (f.components < 1 || f.components > 3) {
      throw std::runtime_error("cannot write XDMF index '" + xdmf_file.string() + "': field '" + f.name + "' has " +
                               std::to_string(f.components) + " components (expected 1 to 3)");
    }
  }
}

/// One Information per field (its unit, and its components if more than one), in first-seen order.
void write_field_table(std::ostream& out, const std::vector<XdmfEntry>& entries) {
  out << "    <Information Name=\"unit_system\" Value=\"cm-g-us: length cm, mass g, time us; pressure and "
         "stress 100 GPa (1 Mbar); specific energy cm^2/us^2 (1e8 J/kg); energy g cm^2/us^2 (1e5 J)\"/>\n";
  std::vector<std::string> seen;
  for (const auto& entry : entries) {
    for (const auto& f : entry.fields) {
      if (f.name == "position" || std::find(seen.begin(), seen.end(), f.name) != seen.end()) continue;
      seen.push_back(f.name);
      out << "    <Information Name=\"unit:" << xml_escape(f.name) << "\" Value=\"" << xml_escape(f.unit) << "\"/>\n";
      if (f.components > 1) {
        out << "    <Information Name=\"components:" << xml_escape(f.name) << "\" Value=\""
            << xdmf_component_names(f.components) << "\"/>\n";
      }
    }
  }
}

void write_grid(std::ostream& out, const XdmfEntry& entry, std::size_t index) {
  const std::string n = std::to_string(entry.particles);
  out << "      <Grid Name=\"step_" << index << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << format_time(entry.time) << "\"/>\n"
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\" NodesPerElement=\"1\">\n"
      << "          " << hdf_item(entry.vertex_file, "polyvertex", n, "Int", 4) << "\n"
      << "        </Topology>\n"
      << "        <Geometry GeometryType=\"XY\">\n"
      << "          " << hdf_item(entry.h5_file, "position", n + " 2", "Float", 8) << "\n"
      << "        </Geometry>\n";
  for (const auto& f : entry.fields) {
    if (f.name == "position") continue;  // already the geometry
    const std::string dims = f.components == 1 ? n : n + " " + std::to_string(f.components);
    out << "        <Attribute Name=\"" << xml_escape(f.name) << "\" AttributeType=\"" << attribute_type(f.components)
        << "\" Center=\"Node\">\n"
        << "          " << hdf_item(entry.h5_file, f.name, dims, f.integer ? "Int" : "Float", f.integer ? 4 : 8) << "\n"
        << "        </Attribute>\n";
  }
  out << "      </Grid>\n";
}

}  // namespace

std::string xdmf_component_names(int components) {
  switch (components) {
    case 1:
      return "";
    case 2:
      return "x y";
    case 3:
      return "xx yy xy";
    default:
      throw std::invalid_argument("a field has 1 to 3 components, not " + std::to_string(components));
  }
}

void write_xdmf(const fs::path& xdmf_file, const std::vector<XdmfEntry>& entries) {
  // Build the whole document first: a bad entry then leaves no file behind at all.
  std::ostringstream doc;
  doc << "<?xml version=\"1.0\" ?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\">\n"
      << "  <Domain>\n";
  for (const auto& entry : entries) check_fields(entry, xdmf_file);
  write_field_table(doc, entries);
  doc << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t i = 0; i < entries.size(); ++i) write_grid(doc, entries[i], i);
  doc << "    </Grid>\n"
      << "  </Domain>\n"
      << "</Xdmf>\n";

  fs::path tmp = xdmf_file;
  tmp += ".tmp";
  const auto fail = [&](const std::string& what) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot write XDMF index '" + xdmf_file.string() + "': " + what);
  };
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) fail("cannot create '" + tmp.string() + "'");
    const std::string text = doc.str();
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) fail("writing '" + tmp.string() + "' failed");
  }
  std::error_code ec;
  fs::rename(tmp, xdmf_file, ec);
  if (ec) fail("cannot rename '" + tmp.string() + "' into place: " + ec.message());
}

void write_vertex_file(const fs::path& file, std::size_t particles) {
  std::vector<std::int32_t> vertices(particles);
  std::iota(vertices.begin(), vertices.end(), 0);
  write_snapshot(file, {}, {}, {{"polyvertex", vertices.data(), particles}});
}

}  // namespace inchm::io
