// Compares a results table (summary.csv or episodes.csv) with an expected table.
//   vs_compare_table EXPECTED.csv ACTUAL.csv
// The expected file is a CSV whose first lines may be comments:
//   # key: controller,task,magnitude,depth,sigma_px     (columns that identify a row)
//   # tolerance: mean_iterations=0,success_rate=0,mean_final_error_px=1e-6   (absolute)
// Every expected row must exist in ACTUAL with each listed column within its tolerance
// (columns without a tolerance must match as text). Exit 0 if all match, 1 otherwise.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, sep)) out.push_back(item);
  return out;
}

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\r')) s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  return s;
}

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::string> keys;
  std::map<std::string, double> tolerance;
  int col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

bool load(const std::string& path, Table* t) {
  std::ifstream f(path);
  if (!f) {
    std::cerr << path << ": cannot open\n";
    return false;
  }
  std::string line;
  while (std::getline(f, line)) {
    line = trim(line);
    if (line.empty()) continue;
    if (line[0] == '#') {
      const std::string body = trim(line.substr(1));
      if (body.rfind("key:", 0) == 0) {
        for (auto& k : split(body.substr(4), ',')) t->keys.push_back(trim(k));
      } else if (body.rfind("tolerance:", 0) == 0) {
        for (auto& kv : split(body.substr(10), ',')) {
          auto p = split(kv, '=');
          if (p.size() == 2) t->tolerance[trim(p[0])] = std::atof(p[1].c_str());
        }
      }
      continue;
    }
    if (t->header.empty()) t->header = split(line, ',');
    else t->rows.push_back(split(line, ','));
  }
  return !t->header.empty();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: vs_compare_table EXPECTED.csv ACTUAL.csv\n";
    return 2;
  }
  Table exp, act;
  if (!load(argv[1], &exp) || !load(argv[2], &act)) return 2;
  if (exp.keys.empty()) {
    std::cerr << argv[1] << ": no '# key:' line\n";
    return 2;
  }
  for (const auto& k : exp.keys)
    if (exp.col(k) < 0 || act.col(k) < 0) {
      std::cerr << "key column '" << k << "' missing\n";
      return 2;
    }
  auto key_of = [](const Table& t, const std::vector<std::string>& row, const std::vector<std::string>& keys) {
    std::string k;
    for (const auto& name : keys) k += row[t.col(name)] + "|";
    return k;
  };
  std::map<std::string, const std::vector<std::string>*> index;
  for (const auto& r : act.rows) index[key_of(act, r, exp.keys)] = &r;

  int failures = 0;
  for (const auto& r : exp.rows) {
    const std::string key = key_of(exp, r, exp.keys);
    auto it = index.find(key);
    if (it == index.end()) {
      std::cerr << "missing row " << key << '\n';
      ++failures;
      continue;
    }
    for (std::size_t c = 0; c < exp.header.size(); ++c) {
      const std::string& name = exp.header[c];
      const int ac = act.col(name);
      if (ac < 0) {
        std::cerr << "column '" << name << "' missing in " << argv[2] << '\n';
        ++failures;
        continue;
      }
      const std::string& want = r[c];
      const std::string& got = (*it->second)[ac];
      auto tol = exp.tolerance.find(name);
      bool ok;
      if (tol != exp.tolerance.end()) {
        const double w = std::atof(want.c_str()), g = std::atof(got.c_str());
        ok = std::abs(w - g) <= tol->second || (std::isnan(w) && std::isnan(g));
      } else {
        ok = want == got;
      }
      if (!ok) {
        std::cerr << key << " " << name << ": expected " << want << ", got " << got;
        if (tol != exp.tolerance.end()) std::cerr << " (tolerance " << tol->second << ")";
        std::cerr << '\n';
        ++failures;
      }
    }
  }
  if (failures) {
    std::cerr << failures << " mismatches\n";
    return 1;
  }
  std::cout << exp.rows.size() << " expected rows match\n";
  return 0;
}
