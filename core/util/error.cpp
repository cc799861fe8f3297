#include "core/util/error.h"

namespace envy {

namespace {
std::string compose(const std::string& where, const std::string& what) {
    return where.empty() ? what : where + ": " + what;
}
}  // namespace

Error::Error(const std::string& where, const std::string& what)
    : std::runtime_error(compose(where, what)), where_(where), what_(what) {}

}  // namespace envy
