#include "bench/runner/results_csv.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <utility>

#include "bench/runner/json_text.h"

namespace famc {
namespace {

using Json = FiguresJson;

// The point's fields that are columns of their own, before the generic ones.
constexpr const char* kIdentity[] = {"sequence", "label", "coder", "descriptor"};

// The shortest text that reads back to `x`; in scientific form below 0.1,
// since pandas' default parser counts the zeros of "0.000961..." against
// its 17 digits (losing up to 1e-12 of the value), and with ".0" on a
// whole real, so a column of reals reads as reals.
std::string RealCell(double x) {
  if (!std::isfinite(x)) return "";  // NaN: null in the JSON
  char buf[64];
  const auto r = x != 0 && std::fabs(x) < 0.1 ? std::to_chars(buf, buf + sizeof buf, x, std::chars_format::scientific)
                                              : std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, r.ptr);
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

std::string Cell(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_number_float()) return RealCell(v.get<double>());
  if (v.is_number()) return JsonText(v);
  return "";  // null
}

// Columns in order of first appearance, each with the cells of every row.
class Columns {
 public:
  size_t Declare(const std::string& column) {
    auto it = index_.find(column);
    if (it == index_.end()) {
      it = index_.emplace(column, names_.size()).first;
      names_.push_back(column);
    }
    return it->second;
  }
  void Set(size_t row, const std::string& column, std::string cell) {
    cells_[{row, Declare(column)}] = std::move(cell);
  }
  const std::vector<std::string>& names() const { return names_; }
  std::string Get(size_t row, size_t column) const {
    const auto it = cells_.find({row, column});
    return it == cells_.end() ? std::string() : it->second;
  }

 private:
  std::vector<std::string> names_;
  std::map<std::string, size_t> index_;
  std::map<std::pair<size_t, size_t>, std::string> cells_;
};

// Every scalar under `j` as a column named by its path; arrays (series) are
// not scalars and have no column.
void Flatten(const Json& j, const std::string& path, size_t row, Columns* out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) Flatten(*it, path + "." + it.key(), row, out);
  } else if (!j.is_array()) {
    out->Set(row, path, Cell(j));
  }
}

bool NeedsQuotes(const std::string& cell) { return cell.find_first_of(",\"\r\n") != std::string::npos; }

}  // namespace

CsvTable PointsCsvTable(const ResultsFile& results) {
  // These columns exist even without points (a header-only table).
  Columns identity, params, swept;
  for (const char* key : kIdentity) identity.Declare(key);
  swept.Declare("swept.key");
  swept.Declare("swept.value");
  std::vector<std::string> groups;  // the other top-level fields, first appearance
  std::map<std::string, Columns> by_group;
  for (size_t row = 0; row < results.points.size(); ++row) {
    const Json point = ToJson(results.points[row]);
    for (const char* key : kIdentity) identity.Set(row, key, Cell(point.at(key)));
    for (const PointParam& q : results.points[row].params) params.Set(row, "param." + q.key, Cell(ToJson(q)));
    const std::optional<PointParam>& s = results.points[row].swept;
    swept.Set(row, "swept.key", s ? s->key : "");
    swept.Set(row, "swept.value", s ? Cell(ToJson(*s)) : "");
    for (auto it = point.begin(); it != point.end(); ++it) {
      const std::string& key = it.key();
      if (key == "params" || key == "swept" ||
          std::find(std::begin(kIdentity), std::end(kIdentity), key) != std::end(kIdentity))
        continue;
      if (!by_group.count(key)) groups.push_back(key);
      if (it->is_object())
        for (auto f = it->begin(); f != it->end(); ++f) Flatten(*f, key + "." + f.key(), row, &by_group[key]);
      else
        Flatten(*it, key, row, &by_group[key]);
    }
  }
  std::vector<const Columns*> order = {&identity, &params, &swept};
  for (const std::string& g : groups) order.push_back(&by_group.at(g));
  CsvTable table;
  for (const Columns* c : order) table.header.insert(table.header.end(), c->names().begin(), c->names().end());
  for (size_t row = 0; row < results.points.size(); ++row) {
    std::vector<std::string> cells;
    for (const Columns* c : order)
      for (size_t k = 0; k < c->names().size(); ++k) cells.push_back(c->Get(row, k));
    table.rows.push_back(std::move(cells));
  }
  return table;
}

std::string CsvText(const CsvTable& table) {
  std::string out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) {
      if (i > 0) out += ',';
      if (!NeedsQuotes(cells[i])) {
        out += cells[i];
        continue;
      }
      out += '"';
      for (char c : cells[i]) {
        if (c == '"') out += '"';
        out += c;
      }
      out += '"';
    }
    out += "\r\n";
  };
  line(table.header);
  for (const auto& row : table.rows) line(row);
  return out;
}

}  // namespace famc
