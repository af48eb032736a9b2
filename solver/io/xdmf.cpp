#include "io/xdmf.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>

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

constexpr std::array<const char*, 3> kComponentSuffix{"_x", "_y", "_z"};

void write_grid(std::ostream& out, const XdmfEntry& entry, std::size_t index, const fs::path& xdmf_file) {
  const std::string n = std::to_string(entry.particles);
  out << "      <Grid Name=\"step_" << index << "\" GridType=\"Uniform\">\n"
      << "        <Time Value=\"" << format_time(entry.time) << "\"/>\n"
      << "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" << n << "\"/>\n"
      << "        <Geometry GeometryType=\"XY\">\n"
      << "          " << hdf_item(entry.h5_file, "position", n + " 2", "Float", 8) << "\n"
      << "        </Geometry>\n";
  for (const auto& [name, components] : entry.fields) {
    if (components < 1 || components > static_cast<int>(kComponentSuffix.size())) {
      throw std::runtime_error("cannot write XDMF index '" + xdmf_file.string() + "': field '" + name + "' has " +
                               std::to_string(components) + " components (expected 1 to 3)");
    }
    if (name == "position") continue;  // already the geometry
    if (components == 1) {
      out << "        <Attribute Name=\"" << xml_escape(name) << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          << "          " << hdf_item(entry.h5_file, name, n, "Float", 8) << "\n"
          << "        </Attribute>\n";
      continue;
    }
    const std::string full = n + " " + std::to_string(components);
    for (int c = 0; c < components; ++c) {
      // HyperSlab rows: start, stride, count, each over (particle, component).
      out << "        <Attribute Name=\"" << xml_escape(name + kComponentSuffix[c])
          << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
          << "          <DataItem ItemType=\"HyperSlab\" Dimensions=\"" << n << " 1\" Type=\"HyperSlab\">\n"
          << "            <DataItem Dimensions=\"3 2\" NumberType=\"UInt\" Format=\"XML\">0 " << c << " 1 1 " << n
          << " 1</DataItem>\n"
          << "            " << hdf_item(entry.h5_file, name, full, "Float", 8) << "\n"
          << "          </DataItem>\n"
          << "        </Attribute>\n";
    }
  }
  for (const auto& name : entry.int_fields) {
    out << "        <Attribute Name=\"" << xml_escape(name) << "\" AttributeType=\"Scalar\" Center=\"Node\">\n"
        << "          " << hdf_item(entry.h5_file, name, n, "Int", 4) << "\n"
        << "        </Attribute>\n";
  }
  out << "      </Grid>\n";
}

}  // namespace

void write_xdmf(const fs::path& xdmf_file, const std::vector<XdmfEntry>& entries) {
  // Build the whole document first: a bad entry then leaves no file behind at all.
  std::ostringstream doc;
  doc << "<?xml version=\"1.0\" ?>\n"
      << "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n"
      << "<Xdmf Version=\"3.0\">\n"
      << "  <Domain>\n"
      << "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
  for (std::size_t i = 0; i < entries.size(); ++i) write_grid(doc, entries[i], i, xdmf_file);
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

}  // namespace inchm::io
