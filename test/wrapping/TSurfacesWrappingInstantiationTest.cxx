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

// Stands in for the Python wrapping where no ITK with wrapping exists: the included fragment, generated at
// configure time from wrapping/*.wrap by GenerateWrapInstantiations.cmake, explicitly instantiates every
// template the .wrap files declare (so every member compiles, as SWIG's wrappers need) and lists the
// itk::Object classes among them, one of which each is created here.

#include "itkMacro.h"
#include "itkObject.h"
#include "itkSmartPointer.h"

#include <cstdlib>
#include <cstring>
#include <exception>
#include <iostream>
#include <type_traits>

namespace tsurfaces_wrapping
{

/** Creates a T with New() and checks that it reports `expectedClassName`; returns 1 on failure, else 0. */
template <typename T>
unsigned int
CheckNewObject(const char * wrappedName, const char * expectedClassName)
{
  try
  {
    const typename T::Pointer object = T::New();
    if (object.IsNull())
    {
      std::cerr << "FAIL " << wrappedName << ": New() returned null" << std::endl;
      return 1;
    }
    const char * const className = object->GetNameOfClass();
    if (className == nullptr || std::strcmp(className, expectedClassName) != 0)
    {
      std::cerr << "FAIL " << wrappedName << ": GetNameOfClass() is \"" << (className ? className : "(null)")
                << "\", expected \"" << expectedClassName << '"' << std::endl;
      return 1;
    }
    std::cout << "ok   " << wrappedName << " (" << className << ')' << std::endl;
    return 0;
  }
  catch (const std::exception & error)
  {
    std::cerr << "FAIL " << wrappedName << ": " << error.what() << std::endl;
    return 1;
  }
}

/** Creates a T with New() and checks that it reports `expectedClassName`; returns 1 on failure, else 0. An abstract
 * interface (TSurfaceForceSource) has no New(): that it compiles as a wrapped type is the check. */
template <typename T>
unsigned int
CheckWrappedObject(const char * wrappedName, const char * expectedClassName)
{
  if constexpr (std::is_abstract<T>::value)
  {
    std::cout << "ok   " << wrappedName << " (an interface, " << expectedClassName << ')' << std::endl;
    return 0;
  }
  else
  {
    return CheckNewObject<T>(wrappedName, expectedClassName);
  }
}

} // namespace tsurfaces_wrapping

#include "TSurfacesWrapInstantiations.inc"

int
main()
{
  std::cout << tsurfaces_wrapping::NumberOfWrappedTypes << " wrapped types from "
            << tsurfaces_wrapping::NumberOfWrapFiles << " .wrap files, " << tsurfaces_wrapping::NumberOfWrappedObjects
            << " of them itk::Object classes" << std::endl;
  if (tsurfaces_wrapping::NumberOfWrappedObjects == 0)
  {
    std::cerr << "FAIL: the .wrap files declare no itk::Object class for this configuration" << std::endl;
    return EXIT_FAILURE;
  }
  const unsigned int failures = tsurfaces_wrapping::CheckWrappedObjects();
  if (failures != 0)
  {
    std::cerr << failures << " of " << tsurfaces_wrapping::NumberOfWrappedObjects << " wrapped classes failed"
              << std::endl;
    return EXIT_FAILURE;
  }
  return EXIT_SUCCESS;
}
