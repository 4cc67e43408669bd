#include "skytrack/gcs/console/controller.hpp"

#include <algorithm>
#include <cstdlib>

namespace skytrack::gcs {

std::string ConsoleController::prompt_label() const {
  switch (mode_) {
    case ConsoleMode::prompt_upload: return "template file: ";
    case ConsoleMode::prompt_param: return "param NAME[=VALUE]: ";
    case ConsoleMode::select: return "select: arrows/HJKL move, +/- size, w/W e/E width/height, Enter send, Esc cancel";
    case ConsoleMode::normal: break;
  }
  return "";
}

ManualRates ConsoleController::jog_rates(MonoTime now) const {
  if (mode_ != ConsoleMode::normal || now >= jog_until_) return {};
  return jog_;
}

void ConsoleController::clamp_box() {
  if (!box_) return;
  auto& b = *box_;
  const int fw = std::max(4, box_frame_.width), fh = std::max(4, box_frame_.height);
  b.w = std::clamp(b.w, 4, fw);
  b.h = std::clamp(b.h, 4, fh);
  b.x = std::clamp(b.x, 0, fw - b.w);
  b.y = std::clamp(b.y, 0, fh - b.h);
}

std::vector<ConsoleAction> ConsoleController::on_prompt_key(KeyPress k) {
  std::vector<ConsoleAction> out;
  if (k.key == Key::escape) {
    mode_ = ConsoleMode::normal;
    input_.clear();
    return out;
  }
  if (k.key == Key::backspace) {
    if (!input_.empty()) input_.pop_back();
    return out;
  }
  if (k.key == Key::character) {
    if (k.ch >= 32 && k.ch < 127 && input_.size() < 512) input_ += k.ch;
    return out;
  }
  if (k.key != Key::enter) return out;
  const std::string text = input_;
  const ConsoleMode was = mode_;
  mode_ = ConsoleMode::normal;
  input_.clear();
  if (was == ConsoleMode::prompt_upload) {
    if (text.empty()) return out;
    out.push_back(action::Upload{text});
    return out;
  }
  if (text.empty()) {
    out.push_back(action::ListParams{});
    return out;
  }
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    if (text.size() > 16) {
      out.push_back(action::Message{"parameter names have at most 16 characters"});
    } else {
      out.push_back(action::ReadParam{text});
    }
    return out;
  }
  const std::string name = text.substr(0, eq), value = text.substr(eq + 1);
  char* end = nullptr;
  const float v = std::strtof(value.c_str(), &end);
  if (name.empty() || name.size() > 16 || value.empty() || end == nullptr || *end != '\0') {
    out.push_back(action::Message{"expected NAME=VALUE with a number, got '" + text + "'"});
    return out;
  }
  out.push_back(action::SetParam{name, v});
  return out;
}

std::vector<ConsoleAction> ConsoleController::on_key(KeyPress k, const std::optional<ShownFrame>& shown,
                                                     MonoTime now) {
  switch (mode_) {
    case ConsoleMode::prompt_upload:
    case ConsoleMode::prompt_param: return on_prompt_key(k);
    case ConsoleMode::select: return on_select_key(k);
    case ConsoleMode::normal: break;
  }
  return on_normal_key(k, shown, now);
}

// Arrows move the box by 4 px (HJKL by 16), + - w W e E resize it, Enter selects it, Escape drops it.
std::vector<ConsoleAction> ConsoleController::on_select_key(KeyPress k) {
  std::vector<ConsoleAction> out;
  auto& b = *box_;
  const auto move = [&](int dx, int dy) {
    b.x += dx;
    b.y += dy;
  };
  const auto grow = [&](int dw, int dh) {
    b.x -= dw / 2;
    b.y -= dh / 2;
    b.w += dw;
    b.h += dh;
  };
  switch (k.key) {
    case Key::up: move(0, -4); break;
    case Key::down: move(0, 4); break;
    case Key::left: move(-4, 0); break;
    case Key::right: move(4, 0); break;
    case Key::escape:
      mode_ = ConsoleMode::normal;
      box_.reset();
      return out;
    case Key::enter:
      out.push_back(action::Select{box_frame_.frame_id, b, box_frame_.width, box_frame_.height,
                                   box_frame_.has_frame_id});
      mode_ = ConsoleMode::normal;
      box_.reset();
      return out;
    case Key::backspace: break;
    case Key::character:
      switch (k.ch) {
        case 'H': move(-16, 0); break;
        case 'L': move(16, 0); break;
        case 'K': move(0, -16); break;
        case 'J': move(0, 16); break;
        case '+': case '=': grow(4, 4); break;
        case '-': grow(-4, -4); break;
        case 'w': grow(-4, 0); break;
        case 'W': grow(4, 0); break;
        case 'e': grow(0, -4); break;
        case 'E': grow(0, 4); break;
        default: break;
      }
      break;
  }
  clamp_box();
  return out;
}

// Arrows jog the gimbal for jog_hold_; letters are the console's commands.
std::vector<ConsoleAction> ConsoleController::on_normal_key(KeyPress k, const std::optional<ShownFrame>& shown,
                                                            MonoTime now) {
  std::vector<ConsoleAction> out;
  const auto jog = [&](double pitch, double yaw) {
    jog_ = ManualRates{pitch, yaw};
    jog_until_ = now + jog_hold_;
  };
  switch (k.key) {
    case Key::up: jog(jog_rate_, 0); break;
    case Key::down: jog(-jog_rate_, 0); break;
    case Key::left: jog(0, -jog_rate_); break;
    case Key::right: jog(0, jog_rate_); break;
    case Key::character:
      switch (k.ch) {
        case 'q': out.push_back(action::Quit{}); break;
        case 'c':
          jog_until_ = now;
          out.push_back(action::Centre{});
          break;
        case 't': out.push_back(action::TrackCentre{}); break;
        case 'x': out.push_back(action::StopTracking{}); break;
        case 'l': out.push_back(action::ListParams{}); break;
        case 'u': mode_ = ConsoleMode::prompt_upload; break;
        case 'p': mode_ = ConsoleMode::prompt_param; break;
        case 's':
          if (auto refused = start_selection(shown, now)) out.push_back(std::move(*refused));
          break;
        default: break;
      }
      break;
    default: break;
  }
  return out;
}

std::optional<ConsoleAction> ConsoleController::start_selection(const std::optional<ShownFrame>& shown,
                                                               MonoTime now) {
  if (!shown || shown->width <= 0 || shown->height <= 0) {
    return action::Message{"no frame received yet: nothing to select in"};
  }
  box_frame_ = *shown;
  box_ = PixelRect{shown->width / 2 - box_px_ / 2, shown->height / 2 - box_px_ / 2, box_px_, box_px_};
  mode_ = ConsoleMode::select;
  jog_until_ = now;
  clamp_box();
  return std::nullopt;
}

}  // namespace skytrack::gcs
