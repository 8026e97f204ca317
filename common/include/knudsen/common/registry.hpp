#pragma once
// Run-time selection by name, in the manner of OpenFOAM's run-time-selectable models: each model
// registers a factory under its name from its own source file, so adding a model means adding one
// file. Asking for a name that is not registered lists the valid names (and the nearest one).

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "knudsen/common/error.hpp"

namespace knudsen {

template <class Product, class... Args>
class Registry {
 public:
  using Factory = std::function<std::unique_ptr<Product>(Args...)>;

  // `kind` names what is being selected in error messages ("theory").
  explicit Registry(std::string kind) : kind_(std::move(kind)) {}

  // Returns true so that registration can initialise a namespace-scope constant.
  bool add(std::string name, Factory factory) {
    if (factories_.count(name)) throw std::logic_error(kind_ + " '" + name + "' registered twice");
    factories_.emplace(std::move(name), std::move(factory));
    return true;
  }

  bool contains(std::string_view name) const { return factories_.find(name) != factories_.end(); }

  std::unique_ptr<Product> create(std::string_view name, Args... args) const {
    const auto found = factories_.find(name);
    if (found == factories_.end()) throw_unknown_name(kind_, name, names());
    return found->second(std::forward<Args>(args)...);
  }

  std::vector<std::string> names() const {  // sorted (std::map keeps them so)
    std::vector<std::string> result;
    for (const auto& entry : factories_) result.push_back(entry.first);
    return result;
  }

  const std::string& kind() const { return kind_; }

 private:
  std::string kind_;
  std::map<std::string, Factory, std::less<>> factories_;
};

}  // namespace knudsen
