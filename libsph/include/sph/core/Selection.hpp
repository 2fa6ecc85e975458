// SelectionTable: the run-time selection table (OpenFOAM's runTimeSelectionTable) that every kind of selectable
// thing uses: kernels, neighbour backends, Krylov solvers, preconditioners, boundary conditions, step modules,
// applications. An entry has a name (as written in case files), a one-line description, its parameters (for the
// listing) and a payload: a factory, or the enum value the name stands for.
//
// get(name) refuses an unknown name with `unknown <kind> 'x', did you mean 'y'? (valid: a, b, c)`. Every table
// enters the catalogue of kinds (selectionKinds()) when it is made, which `sphRun --list-plugins` prints, so a new
// kind is listed without touching the app. Tables are made on first use (function-local statics), so entries
// may register from static initialisers in any file, or from a plugin library when it is loaded.
#pragma once
#include "sph/core/Error.hpp"
#include "sph/core/Names.hpp"

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

namespace sph {

struct SelectableParameter {
  std::string name, type, description; // type: "a number >= 0, default 1", "D numbers", ...
};

struct Selectable {
  std::string name, description;
  std::vector<SelectableParameter> parameters;
};

// The catalogue: every table's kind and its entries, in the order the tables were made.
struct SelectionKind {
  std::string kind;
  std::function<std::vector<Selectable>()> entries;
  const void* owner = nullptr; // the table (it leaves the catalogue when destroyed)
};
void addSelectionKind(SelectionKind kind);
void removeSelectionKind(const void* owner);
std::vector<SelectionKind> selectionKinds();

template <class Payload> class SelectionTable {
public:
  struct Entry {
    Selectable info;
    Payload payload;
  };
  // sorted: list names alphabetically (else in registration order)
  explicit SelectionTable(std::string kind, bool sorted = false) : kind_(std::move(kind)), sorted_(sorted) {
    addSelectionKind({kind_,
                      [this] {
                        std::vector<Selectable> v;
                        for (const auto& e : entries_) v.push_back(e.info);
                        return v;
                      },
                      this});
  }
  ~SelectionTable() { removeSelectionKind(this); }
  // A table whose entries are known where it is made (each one checked as by add).
  SelectionTable(std::string kind, std::vector<Entry> entries) : SelectionTable(std::move(kind)) {
    for (auto& e : entries) add(std::move(e.info), std::move(e.payload));
  }
  SelectionTable(const SelectionTable&) = delete;
  SelectionTable& operator=(const SelectionTable&) = delete;

  // A second entry of one name is an internal error.
  SelectionTable& add(Selectable info, Payload payload) {
    SPH_CHECK(!info.name.empty() && !find(info.name), kind_ << " '" << info.name << "' registered twice or without a name");
    entries_.push_back({std::move(info), std::move(payload)});
    if (sorted_)
      std::stable_sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) { return a.info.name < b.info.name; });
    return *this;
  }
  // The payload of `name` into `out`; false (out untouched) when there is no such entry.
  bool lookup(const std::string& name, Payload& out) const {
    const Entry* e = find(name);
    if (e) out = e->payload;
    return e != nullptr;
  }
  // The name of the entry whose payload is `payload` (enum-valued tables); an internal error if there is none.
  const std::string& nameOf(const Payload& payload) const {
    for (const auto& e : entries_)
      if (e.payload == payload) return e.info.name;
    throw InternalError(kind_ + " without a name");
  }
  const Entry* find(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.info.name == name) return &e;
    return nullptr;
  }
  // The entry, or a UserError naming the closest valid name and all of them.
  const Entry& get(const std::string& name) const {
    if (const Entry* e = find(name)) return *e;
    throw UserError(unknown(name), "valid: " + joinNames(names()));
  }
  // "unknown kernel 'x', did you mean 'y'?"
  std::string unknown(const std::string& name) const {
    const std::string near = closestMatch(name, names());
    return "unknown " + kind_ + " '" + name + "'" + (near.empty() ? "" : ", did you mean '" + near + "'?");
  }
  std::vector<std::string> names() const {
    std::vector<std::string> n;
    for (const auto& e : entries_) n.push_back(e.info.name);
    return n;
  }
  const std::vector<Entry>& entries() const { return entries_; }
  const std::string& kind() const { return kind_; }

private:
  std::string kind_;
  bool sorted_;
  std::vector<Entry> entries_;
};

} // namespace sph
