// The non-volatile memory a microcontroller keeps its learned state in: a
// region of NOR-like flash. Erase sets whole erase units to 0xFF; programming
// can only clear bits (what a real NOR flash does); reads are exact. The
// A/B slot store (ab_slot_store.hpp) is written against this interface, and
// ram_flash.hpp emulates it in RAM, torn writes included. Virtual calls are
// fine here: storage runs between trials, never on the cycle path.
#pragma once

#include <cstddef>

#include "ilc/hal/storage/store_status.hpp"

namespace ilc::hal::storage {

class FlashRegion {
 public:
  virtual ~FlashRegion() = default;
  virtual std::size_t size() const noexcept = 0;        // bytes
  virtual std::size_t erase_unit() const noexcept = 0;  // bytes per erasable sector (a divisor of size())
  // [offset, offset + length) must be whole erase units.
  virtual StoreStatus erase(std::size_t offset, std::size_t length) noexcept = 0;
  virtual StoreStatus program(std::size_t offset, const unsigned char* data, std::size_t length) noexcept = 0;
  virtual StoreStatus read(std::size_t offset, unsigned char* data, std::size_t length) const noexcept = 0;
};

}  // namespace ilc::hal::storage
