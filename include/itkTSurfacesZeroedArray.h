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
#ifndef itkTSurfacesZeroedArray_h
#define itkTSurfacesZeroedArray_h

#include "itkMacro.h"

#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <new>
#include <type_traits>
#include <utility>

#if defined(__unix__) || defined(__APPLE__)
#  include <sys/mman.h>
#  define TSURFACES_ZEROED_ARRAY_MAPS_PAGES 1
#else
#  define TSURFACES_ZEROED_ARRAY_MAPS_PAGES 0
#endif

namespace itk
{

/** \class TSurfacesZeroedArray
 * \brief A fixed-size array of plain values that starts as zeros and costs memory only where it is written: the
 * per-vertex state of a grid (thesis 1.3.4, the "virtual grid": only the part of the grid near the model is ever
 * touched).
 *
 * The array is mapped from the system as anonymous pages, which read as zeros and take no memory until first
 * written; a std::vector would write every zero, so a small model on a 512^3 grid paid for 268 MB of vertex state
 * zeroed at every grid level (issue 14). An array smaller than SmallestMappedBytes is an ordinary zeroed allocation
 * instead: a fresh mapping faults in every page the model touches, about 10 us a page on the virtual machines
 * measured here, where the allocator's heap is mostly in the process already and zeroing it costs less (a 2D
 * slice's three grid levels: 35 page faults, a fifth of its 1.8 ms evolution). So is every array where pages
 * cannot be mapped.
 *
 * \ingroup TSurfaces
 */
template <typename T>
class ITK_TEMPLATE_EXPORT TSurfacesZeroedArray
{
  static_assert(std::is_trivially_copyable<T>::value, "a zeroed array holds plain values");

public:
  /** Arrays of at least this many bytes are mapped pages; smaller ones are a zeroed allocation. */
  static constexpr std::size_t SmallestMappedBytes = std::size_t{ 1 } << 20;

  TSurfacesZeroedArray() = default;
  /** `count` zeros; throws std::bad_alloc when the system has no room for them. */
  explicit TSurfacesZeroedArray(std::size_t count) : m_Data(Map(count)), m_Size(count) {}
  TSurfacesZeroedArray(const TSurfacesZeroedArray & other) : TSurfacesZeroedArray(other.m_Size)
  {
    if (m_Size > 0)
    {
      std::memcpy(m_Data, other.m_Data, m_Size * sizeof(T));
    }
  }
  TSurfacesZeroedArray(TSurfacesZeroedArray && other) noexcept
      : m_Data(std::exchange(other.m_Data, nullptr)), m_Size(std::exchange(other.m_Size, 0))
  {}
  TSurfacesZeroedArray &
  operator=(TSurfacesZeroedArray other) noexcept
  {
    std::swap(m_Data, other.m_Data);
    std::swap(m_Size, other.m_Size);
    return *this;
  }
  ~TSurfacesZeroedArray() { Unmap(m_Data, m_Size); }

  std::size_t
  size() const
  {
    return m_Size;
  }
  bool
  empty() const
  {
    return m_Size == 0;
  }
  T *
  data()
  {
    return m_Data;
  }
  const T *
  data() const
  {
    return m_Data;
  }
  T &
  operator[](std::size_t i)
  {
    return m_Data[i];
  }
  const T &
  operator[](std::size_t i) const
  {
    return m_Data[i];
  }
  T *
  begin()
  {
    return m_Data;
  }
  T *
  end()
  {
    return m_Data + m_Size;
  }
  const T *
  begin() const
  {
    return m_Data;
  }
  const T *
  end() const
  {
    return m_Data + m_Size;
  }

private:
  static T *
  Map(std::size_t count)
  {
    if (count == 0)
    {
      return nullptr;
    }
    if (count > static_cast<std::size_t>(-1) / sizeof(T))
    {
      throw std::bad_alloc();
    }
#if TSURFACES_ZEROED_ARRAY_MAPS_PAGES
    if (Mapped(count))
    {
      void * pages = mmap(nullptr, count * sizeof(T), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
      if (pages == MAP_FAILED)
      {
        throw std::bad_alloc();
      }
      return static_cast<T *>(pages);
    }
#endif
    void * memory = std::calloc(count, sizeof(T));
    if (memory == nullptr)
    {
      throw std::bad_alloc();
    }
    return static_cast<T *>(memory);
  }
  static void
  Unmap(T * data, std::size_t count)
  {
    if (data == nullptr)
    {
      return;
    }
#if TSURFACES_ZEROED_ARRAY_MAPS_PAGES
    if (Mapped(count))
    {
      munmap(data, count * sizeof(T));
      return;
    }
#endif
    std::free(data);
  }

  /** Whether an array of `count` values is mapped pages (else a zeroed allocation). */
  static constexpr bool
  Mapped(std::size_t count)
  {
    return TSURFACES_ZEROED_ARRAY_MAPS_PAGES && count * sizeof(T) >= SmallestMappedBytes;
  }

  T *         m_Data{ nullptr };
  std::size_t m_Size{ 0 };
};

} // end namespace itk

#endif
