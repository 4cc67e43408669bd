#pragma once
// The visitor of a std::variant from one lambda per alternative: std::visit(Overloaded{[](A&) {…},
// [](B&) {…}}, v).
namespace skytrack {

template <class... Fs>
struct Overloaded : Fs... {
  using Fs::operator()...;
};
template <class... Fs>
Overloaded(Fs...) -> Overloaded<Fs...>;

}  // namespace skytrack
