// The error table of docs/ERRORS.md, read from the document itself: each row names a
// loader, a file name and the file's bytes, and the message it must produce. The test
// writes the file, loads it and compares the message (exactly, after the file's label;
// a row ending in "..." compares its start). So the document and the loaders cannot
// drift apart: a changed message fails here until the table says so.
//
// POSEMLS_ERROR_TABLE_DUMP=1 prints every row's actual message instead of failing (for
// writing new rows).

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>

#include "posemls/base/errors.h"
#include "posemls/mesh/mesh_io.h"
#include "posemls/project/project.h"
#include "posemls/rig/rig_io.h"
#include "test_paths.h"

namespace posemls {
namespace {

namespace fs = std::filesystem;

struct ErrorRow {
  std::size_t line = 0;  ///< in docs/ERRORS.md
  std::string loader, situation, message, file, input;
};

/// Splits a table row at the '|' that are not escaped ("\|" stays in the cell).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += "\\|";
      ++i;
    } else if (line[i] == '|') {
      out.push_back(cell);
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  for (auto& c : out) {
    while (!c.empty() && c.front() == ' ') c.erase(c.begin());
    while (!c.empty() && c.back() == ' ') c.pop_back();
  }
  return out;
}

/// A cell's text without the backticks around it.
std::string code(std::string cell) {
  if (cell.size() >= 2 && cell.front() == '`' && cell.back() == '`') cell = cell.substr(1, cell.size() - 2);
  return cell;
}

/// The bytes an input cell stands for: \n \r \t \\ \| \xNN, and \R{N}{TEXT} for TEXT
/// repeated N times.
std::string unescape(const std::string& text, std::size_t line) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\\' || i + 1 >= text.size()) {
      out += text[i];
      continue;
    }
    const char c = text[++i];
    if (c == 'n') out += '\n';
    else if (c == 'r')
      out += '\r';
    else if (c == 't')
      out += '\t';
    else if (c == '\\' || c == '|')
      out += c;
    else if (c == 'x' && i + 2 < text.size()) {
      out += char(std::stoi(text.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else if (c == 'R') {
      const std::size_t countEnd = text.find('}', i);
      const std::size_t textEnd = text.find('}', countEnd + 2);
      if (countEnd == std::string::npos || textEnd == std::string::npos)
        throw std::runtime_error("bad \\R at line " + std::to_string(line));
      const std::size_t count = std::stoul(text.substr(i + 2, countEnd - i - 2));
      const std::string piece = unescape(text.substr(countEnd + 2, textEnd - countEnd - 2), line);
      for (std::size_t k = 0; k < count; ++k) out += piece;
      i = textEnd;
    } else {
      throw std::runtime_error("unknown escape \\" + std::string(1, c) + " at line " + std::to_string(line));
    }
  }
  return out;
}

/// `text` as a table cell: the inverse of unescape (for the dump).
std::string escapeCell(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '\\') out += "\\\\";
    else if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += "\\n";
    else if (c == '`')
      out += "\\x60";
    else
      out += c;
  }
  return out;
}

/// The rows between "<!-- error-table -->" and "<!-- /error-table -->".
std::vector<ErrorRow> readTable() {
  std::ifstream in(test::sourceDir() / "docs" / "ERRORS.md");
  std::vector<ErrorRow> rows;
  std::string line;
  std::size_t number = 0;
  bool inside = false;
  while (std::getline(in, line)) {
    ++number;
    if (line.find("<!-- error-table -->") != std::string::npos) inside = true;
    if (line.find("<!-- /error-table -->") != std::string::npos) inside = false;
    if (!inside || line.rfind("| ", 0) != 0) continue;
    const auto c = cells(line);
    if (c.size() != 5 || c[0] == "loader") continue;
    ErrorRow row;
    row.line = number;
    row.loader = c[0];
    row.situation = c[1];
    row.message = unescape(code(c[2]), number);
    row.file = code(c[3]);
    row.input = unescape(code(c[4]), number);
    rows.push_back(row);
  }
  return rows;
}

/// The message of the posemls::Error loading the row's file throws, without its label.
std::string actualMessage(const ErrorRow& row, const fs::path& folder) {
  const fs::path file = folder / row.file;
  {
    std::ofstream out(file, std::ios::binary);
    out.write(row.input.data(), std::streamsize(row.input.size()));
  }
  std::string label;
  try {
    if (row.loader == "mesh") {
      label = "mesh '" + file.string() + "': ";
      (void)loadMesh(file);
    } else if (row.loader == "rig") {
      label = "rig '" + row.file + "': ";
      (void)loadRig(file);
    } else if (row.loader == "pose") {
      label = "pose '" + row.file + "': ";
      static const Rig rig = rigFromJsonText(R"({"format": "posemls-rig", "version": 1, "name": "arm", "handles": [
          {"name": "root", "type": "point", "position": [0, 0, 0], "radius": 0.1},
          {"name": "arm.L", "type": "ellipsoid", "head": [0, 1, 0], "tail": [1, 1, 0], "radius": 0.1, "parent": "root"},
          {"name": "arm.R", "type": "ellipsoid", "head": [0, 1, 0], "tail": [-1, 1, 0], "radius": 0.1, "parent": "root"}]})",
                                             "arm.json");
      (void)loadPose(file, rig);
    } else if (row.loader == "project") {
      label = "project '" + row.file + "': ";
      (void)loadProject(file);
    } else {
      return "(unknown loader '" + row.loader + "')";
    }
  } catch (const Error& e) {
    const std::string what = e.what();
    return what.rfind(label, 0) == 0 ? what.substr(label.size()) : "(label missing) " + what;
  } catch (const std::exception& e) {
    return std::string("(not a posemls::Error) ") + e.what();
  }
  return "(no error)";
}

TEST(ErrorTable, EveryDocumentedMessageIsWhatTheLoaderSays) {
  const auto rows = readTable();
  ASSERT_GT(rows.size(), 100u) << "docs/ERRORS.md: the table was not found or is short";
  const fs::path folder = test::scratchDir("error_table");
  const bool dump = std::getenv("POSEMLS_ERROR_TABLE_DUMP") != nullptr;
  std::set<std::string> files;
  for (const ErrorRow& row : rows) {
    EXPECT_TRUE(files.insert(row.loader + "/" + row.file).second) << "docs/ERRORS.md:" << row.line << ": file name used twice";
    const std::string actual = actualMessage(row, folder);
    if (dump) {
      std::printf("%s/%s\t%s\n", row.loader.c_str(), row.file.c_str(), escapeCell(actual).c_str());
      continue;
    }
    const bool prefix = row.message.size() > 3 && row.message.compare(row.message.size() - 3, 3, "...") == 0;
    const bool matches = prefix ? actual.rfind(row.message.substr(0, row.message.size() - 3), 0) == 0 : actual == row.message;
    EXPECT_TRUE(matches) << "docs/ERRORS.md:" << row.line << " (" << row.situation << ")\n  documented: " << row.message
                         << "\n  actual:     " << actual;
  }
}

}  // namespace
}  // namespace posemls
