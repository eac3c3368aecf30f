#pragma once
// The list of one kind of sub-model a scene chooses from (the normal laws, the
// tangential ones), in the order `granflow keys` shows them. It is the one row a
// new law adds: the scene's choice table (names, help lines, parsing, the
// stored text), compose()'s instantiation and the stability bound's force are
// all read off it, so no other file names the laws one by one.
//
// Each law L in the list gives `name` (its value in scene files), `help` (its
// line in `granflow keys`) and its force. The dt bound (integrate/stability.hpp)
// linearises L::Linear where L names one (a clamp or a cap that a contact in
// its linear regime never reaches), else L itself.
#include <array>
#include <cstddef>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

namespace granflow::sim::contact {

template <class... Laws>
struct LawList {
  static constexpr std::size_t size = sizeof...(Laws);
  static constexpr std::array<std::string_view, size> names{Laws::name...};
  static constexpr std::array<std::string_view, size> helps{Laws::help...};

  // The position of L in the list (a compile error if L is not in it).
  template <class L>
  static constexpr std::size_t index_of() {
    constexpr std::array<bool, size> same{std::is_same_v<L, Laws>...};
    std::size_t k = 0;
    while (k < size && !same[k]) ++k;
    return k;
  }

  // f(law) with a value of the law at `index`: the one place a run-time choice
  // becomes a type (f is instantiated for every law of the list).
  template <class F>
  static decltype(auto) visit(std::size_t index, F&& f) {
    return std::visit(std::forward<F>(f), make(index));
  }

 private:
  static std::variant<Laws...> make(std::size_t index) {
    std::variant<Laws...> out;
    std::size_t k = 0;
    ((k++ == index ? (out = Laws{}, 0) : 0), ...);
    return out;
  }
};

// The law the dt bound linearises in place of L (see above).
template <class L, class = void>
struct LinearOf {
  using type = L;
};
template <class L>
struct LinearOf<L, std::void_t<typename L::Linear>> {
  using type = typename L::Linear;
};
template <class L>
using linear_of = typename LinearOf<L>::type;

}  // namespace granflow::sim::contact
