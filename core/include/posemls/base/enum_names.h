#pragma once
// The one contract of every enum's names (in files, on the command line, in reports): a
// table of {value, name} pairs in the enum's .cpp, one row per value, and
//   xName(value)        -> enumName(kTable, value)
//   xFromName(text)     -> enumFromName(kTable, text): nullopt for an unknown name, or
//                          requireEnumName<Error>(kTable, text, "what"), which throws
//                          Error("unknown what 'text' (expected a, b or c)").

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

namespace posemls {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

/// The name of `value`; the table's first name for a value it lacks (a cast out of range).
template <class E, std::size_t N>
const char* enumName(const EnumName<E> (&table)[N], E value) {
  for (const EnumName<E>& row : table)
    if (row.value == value) return row.name;
  return table[0].name;
}

/// The value called `name` (exactly), or nullopt.
template <class E, std::size_t N>
std::optional<E> enumFromName(const EnumName<E> (&table)[N], std::string_view name) {
  for (const EnumName<E>& row : table)
    if (name == row.name) return row.value;
  return std::nullopt;
}

/// The names in table order as a sentence's list: "a, b or c".
template <class E, std::size_t N>
std::string enumNameList(const EnumName<E> (&table)[N]) {
  std::string out;
  for (std::size_t i = 0; i < N; ++i) {
    if (i > 0) out += i + 1 == N ? " or " : ", ";
    out += table[i].name;
  }
  return out;
}

/// The value called `name`, or throws Error("unknown <what> '<name>' (expected ...)").
template <class Error, class E, std::size_t N>
E requireEnumName(const EnumName<E> (&table)[N], std::string_view name, const char* what) {
  if (const std::optional<E> value = enumFromName(table, name)) return *value;
  throw Error("unknown " + std::string(what) + " '" + std::string(name) + "' (expected " + enumNameList(table) + ")");
}

}  // namespace posemls
