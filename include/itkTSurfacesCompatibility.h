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
#ifndef itkTSurfacesCompatibility_h
#define itkTSurfacesCompatibility_h

#include "itkConfigure.h"
#include "itkMacro.h"

/** \file
 * Small shims that let TSurfaces build against Debian's ITK 5.2 and against ITK 5.4 / 6.x.
 *
 * ITK 5.4 replaced `itkTypeMacro(Class, Superclass)` with `itkOverrideGetNameOfClassMacro(Class)`;
 * ITK 6 removed the old spelling. `itkTSurfacesTypeMacro` expands to whichever the ITK in use has.
 */
#if ITK_VERSION_MAJOR > 5 || (ITK_VERSION_MAJOR == 5 && ITK_VERSION_MINOR >= 4)
#  define itkTSurfacesTypeMacro(thisClass, superclass) itkOverrideGetNameOfClassMacro(thisClass)
#else
#  define itkTSurfacesTypeMacro(thisClass, superclass) itkTypeMacro(thisClass, superclass)
#endif

/** `TSurfaces_COLD_FUNCTION` marks a function that runs rarely (an error path) so that its callers, kept
 * small, are inlined: `noinline, cold` with GCC and Clang, `noinline` with MSVC, nothing elsewhere. Place it
 * after the standard attributes: `[[noreturn]] TSurfaces_COLD_FUNCTION static void ThrowFull();`. */
#if defined(__GNUC__) || defined(__clang__)
#  define TSurfaces_COLD_FUNCTION __attribute__((noinline, cold))
#elif defined(_MSC_VER)
#  define TSurfaces_COLD_FUNCTION __declspec(noinline)
#else
#  define TSurfaces_COLD_FUNCTION
#endif

#endif
