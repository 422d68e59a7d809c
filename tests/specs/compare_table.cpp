// Compares a results table (summary.csv or episodes.csv) with an expected table.
//   vs_compare_table EXPECTED.csv ACTUAL.csv
// The expected file is a CSV whose first lines may be comments:
//   # key: controller,task,magnitude,depth,sigma_px     (columns that identify a row)
//   # tolerance: mean_iterations=0,success_rate=0,mean_final_error_px=1e-6   (absolute)
// Every expected row must exist in ACTUAL with each listed column within its tolerance
// (columns without a tolerance must match as text). Exit 0 if all match, 1 otherwise; 2 when
// the expected file cannot say anything (no rows, a row of the wrong width, a tolerance on a
// column it does not have or that is no number, a key repeated), so that it never passes by
// comparing nothing.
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

// A whole field read as a number ("nan" included); false for text or an empty field.
bool number(const std::string& s, double* v) {
  if (s.empty()) return false;
  char* end = nullptr;
  *v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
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
          double tol = 0;
          if (p.size() != 2 || !number(trim(p[1]), &tol) || !(tol >= 0)) {
            std::cerr << path << ": tolerance '" << trim(kv) << "' is not column=number\n";
            return false;
          }
          t->tolerance[trim(p[0])] = tol;
        }
      }
      continue;
    }
    if (t->header.empty()) t->header = split(line, ',');
    else t->rows.push_back(split(line, ','));
  }
  if (t->header.empty()) {
    std::cerr << path << ": no header\n";
    return false;
  }
  for (std::size_t i = 0; i < t->rows.size(); ++i)
    if (t->rows[i].size() != t->header.size()) {
      std::cerr << path << ": row " << i + 1 << " has " << t->rows[i].size() << " fields, the header "
                << t->header.size() << '\n';
      return false;
    }
  return true;
}

// The key of a row: its key columns' text, joined.
std::string key_of(const Table& t, const std::vector<std::string>& row,
                   const std::vector<std::string>& keys) {
  std::string k;
  for (const auto& name : keys) k += row[t.col(name)] + "|";
  return k;
}

// False, having said why, when the expected table cannot say anything: no key line, no rows, a
// key column either table lacks, a tolerance on no column.
bool expected_table_usable(const Table& exp, const Table& act, const std::string& exp_path) {
  if (exp.keys.empty()) {
    std::cerr << exp_path << ": no '# key:' line\n";
    return false;
  }
  if (exp.rows.empty()) {
    std::cerr << exp_path << ": no expected rows\n";
    return false;
  }
  for (const auto& k : exp.keys)
    if (exp.col(k) < 0 || act.col(k) < 0) {
      std::cerr << "key column '" << k << "' missing\n";
      return false;
    }
  for (const auto& [name, tol] : exp.tolerance)
    if (exp.col(name) < 0) {
      std::cerr << exp_path << ": tolerance for '" << name << "', which is no column of the table\n";
      return false;
    }
  return true;
}

// The actual rows by key into *index; false, having said which, when a key is repeated in
// either table.
bool index_by_key(const Table& exp, const Table& act, const std::string& exp_path,
                  const std::string& act_path,
                  std::map<std::string, const std::vector<std::string>*>* index) {
  for (const auto& r : act.rows)
    if (!index->emplace(key_of(act, r, exp.keys), &r).second) {
      std::cerr << act_path << ": two rows of " << key_of(act, r, exp.keys) << '\n';
      return false;
    }
  std::map<std::string, int> expected_keys;
  for (const auto& r : exp.rows)
    if (++expected_keys[key_of(exp, r, exp.keys)] == 2) {
      std::cerr << exp_path << ": two rows of " << key_of(exp, r, exp.keys) << '\n';
      return false;
    }
  return true;
}

// The mismatches of one expected row against its actual row, each said on stderr.
int row_mismatches(const Table& exp, const Table& act, const std::string& act_path,
                   const std::string& key, const std::vector<std::string>& want_row,
                   const std::vector<std::string>& got_row) {
  int failures = 0;
  for (std::size_t c = 0; c < exp.header.size(); ++c) {
    const std::string& name = exp.header[c];
    const int ac = act.col(name);
    if (ac < 0) {
      std::cerr << "column '" << name << "' missing in " << act_path << '\n';
      ++failures;
      continue;
    }
    const std::string& want = want_row[c];
    const std::string& got = got_row[ac];
    auto tol = exp.tolerance.find(name);
    bool ok;
    if (tol != exp.tolerance.end()) {
      double w = 0, g = 0;
      ok = number(want, &w) && number(got, &g) &&
           (std::abs(w - g) <= tol->second || (std::isnan(w) && std::isnan(g)));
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
  return failures;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: vs_compare_table EXPECTED.csv ACTUAL.csv\n";
    return 2;
  }
  Table exp, act;
  if (!load(argv[1], &exp) || !load(argv[2], &act)) return 2;
  if (!expected_table_usable(exp, act, argv[1])) return 2;
  std::map<std::string, const std::vector<std::string>*> index;
  if (!index_by_key(exp, act, argv[1], argv[2], &index)) return 2;

  int failures = 0;
  for (const auto& r : exp.rows) {
    const std::string key = key_of(exp, r, exp.keys);
    auto it = index.find(key);
    if (it == index.end()) {
      std::cerr << "missing row " << key << '\n';
      ++failures;
      continue;
    }
    failures += row_mismatches(exp, act, argv[2], key, r, *it->second);
  }
  if (failures) {
    std::cerr << failures << " mismatches\n";
    return 1;
  }
  std::cout << exp.rows.size() << " expected rows match\n";
  return 0;
}
