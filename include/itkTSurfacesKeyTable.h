/*=========================================================================
 *
 *  Copyright NumFOCUS
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         https://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/
#ifndef itkTSurfacesKeyTable_h
#define itkTSurfacesKeyTable_h

#include "itkMacro.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace itk
{

/** \class TSurfacesKeyTable
 * \brief An open-addressing hash table from 64-bit grid keys (edges, simplices, nodes) to small values.
 *
 * The engine's per-step tables (thesis 4.3.4: the edge crossings of phase 1, the nodes on their edges, the
 * simplices a step rebuilds) are looked up millions of times; one flat array with linear probing avoids the
 * allocation per entry of a node-based map. Erasing leaves a tombstone that a later insertion of the same key
 * revives; growing drops the tombstones. Clear() costs the entries used since the last Clear(). Values move
 * when the table grows: hold keys, not pointers.
 *
 * \ingroup TSurfaces
 */
template <typename TValue>
class ITK_TEMPLATE_EXPORT TSurfacesKeyTable
{
public:
  /** The value of `key`, inserted as TValue{} when absent. */
  TValue &
  operator[](std::uint64_t key)
  {
    if (2 * (m_Used.size() + 1) > m_Keys.size())
    {
      Grow();
    }
    std::size_t slot = Slot(key);
    while (m_Keys[slot] != Empty && m_Keys[slot] != key)
    {
      slot = (slot + 1) & (m_Keys.size() - 1);
    }
    if (m_Keys[slot] == Empty)
    {
      m_Keys[slot] = key;
      m_Values[slot] = TValue{};
      m_Live[slot] = 1;
      m_Used.push_back(slot);
      ++m_Size;
    }
    else if (m_Live[slot] == 0)
    {
      m_Values[slot] = TValue{};
      m_Live[slot] = 1;
      ++m_Size;
    }
    return m_Values[slot];
  }

  /** Inserts `key`; false when it was present already. */
  bool
  Insert(std::uint64_t key)
  {
    const std::size_t before = m_Size;
    (*this)[key];
    return m_Size != before;
  }

  const TValue *
  Find(std::uint64_t key) const
  {
    const std::size_t slot = SlotOf(key);
    return slot == NotFound ? nullptr : &m_Values[slot];
  }
  TValue *
  Find(std::uint64_t key)
  {
    const std::size_t slot = SlotOf(key);
    return slot == NotFound ? nullptr : &m_Values[slot];
  }

  /** Asks the processor for the cache lines of `key`'s first slot, ahead of a lookup that would miss them. */
  void
  Prefetch(std::uint64_t key) const
  {
#if defined(__GNUC__) || defined(__clang__)
    if (!m_Keys.empty())
    {
      const std::size_t slot = Slot(key);
      __builtin_prefetch(m_Keys.data() + slot);
      __builtin_prefetch(m_Values.data() + slot);
      __builtin_prefetch(m_Live.data() + slot);
    }
#else
    (void)key;
#endif
  }

  void
  Erase(std::uint64_t key)
  {
    const std::size_t slot = SlotOf(key);
    if (slot != NotFound)
    {
      m_Live[slot] = 0;
      --m_Size;
    }
  }

  std::size_t
  Size() const
  {
    return m_Size;
  }

  /** Room for `count` entries without growing. */
  void
  Reserve(std::size_t count)
  {
    if (2 * count > m_Keys.size())
    {
      Grow(2 * count);
    }
  }

  void
  Clear()
  {
    for (const std::size_t slot : m_Used)
    {
      m_Keys[slot] = Empty;
      m_Live[slot] = 0;
    }
    m_Used.clear();
    m_Size = 0;
  }

  /** Calls visit(key, value) for every entry, in insertion order. */
  template <typename TVisit>
  void
  ForEach(TVisit visit) const
  {
    for (const std::size_t slot : m_Used)
    {
      if (m_Live[slot] != 0)
      {
        visit(m_Keys[slot], m_Values[slot]);
      }
    }
  }

private:
  static constexpr std::uint64_t Empty = ~std::uint64_t{ 0 };
  static constexpr std::size_t   NotFound = ~std::size_t{ 0 };

  std::size_t
  Slot(std::uint64_t key) const
  {
    // Fibonacci hashing spreads the packed grid keys, whose low bits are structured.
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 20) & (m_Keys.size() - 1);
  }

  std::size_t
  SlotOf(std::uint64_t key) const
  {
    if (m_Keys.empty())
    {
      return NotFound;
    }
    for (std::size_t slot = Slot(key); m_Keys[slot] != Empty; slot = (slot + 1) & (m_Keys.size() - 1))
    {
      if (m_Keys[slot] == key)
      {
        return m_Live[slot] != 0 ? slot : NotFound;
      }
    }
    return NotFound;
  }

  void
  Grow(std::size_t smallestCapacity = 0)
  {
    std::vector<std::uint64_t> keys;
    std::vector<TValue>        values;
    std::vector<std::uint8_t>  live;
    keys.swap(m_Keys);
    values.swap(m_Values);
    live.swap(m_Live);
    const std::vector<std::size_t> used = std::move(m_Used);
    m_Used.clear();
    m_Size = 0;
    // Sized by the live entries: a table whose entries come and go keeps its size, dropping the tombstones.
    std::size_t capacity = 1024;
    for (const std::size_t slot : used)
    {
      m_Size += live[slot];
    }
    while (capacity < 4 * (m_Size + 1) || capacity < smallestCapacity)
    {
      capacity *= 2;
    }
    m_Size = 0;
    m_Keys.assign(capacity, Empty);
    m_Values.resize(m_Keys.size());
    m_Live.assign(m_Keys.size(), 0);
    for (const std::size_t slot : used)
    {
      if (live[slot] != 0)
      {
        (*this)[keys[slot]] = values[slot];
      }
    }
  }

  std::vector<std::uint64_t> m_Keys{};
  std::vector<TValue>        m_Values{};
  std::vector<std::uint8_t>  m_Live{};
  /** Slots taken since the last Clear(), in insertion order. */
  std::vector<std::size_t> m_Used{};
  std::size_t              m_Size{ 0 };
};

} // end namespace itk

#endif
