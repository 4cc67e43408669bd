#pragma once
// What every interface of the project is (a transport, a CAN bus, a gimbal driver): an implementation is
// owned and deleted through a pointer to the interface, and never copied (an open port, socket or bus
// has one owner).
//
//   class CanBus : public Interface { public: virtual ... = 0; };

namespace skytrack {

class Interface {
 public:
  virtual ~Interface() = default;
  Interface(const Interface&) = delete;
  Interface& operator=(const Interface&) = delete;

 protected:
  Interface() = default;
};

}  // namespace skytrack
