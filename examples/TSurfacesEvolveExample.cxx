/*=========================================================================
 *
 *  TSurfaces: main example (placeholder).
 *
 *  Licensed under the Apache License, Version 2.0 (see LICENSE).
 *
 *=========================================================================*/
// Usage: TSurfacesEvolveExample [outputDirectory]
// Placeholder; the real evolution demo replaces this body.

#include <cstdlib>
#include <iostream>

int
main(int argc, char * argv[])
{
  std::cout << "TSurfaces" << std::endl;
  if (argc > 1)
  {
    std::cout << "Output directory: " << argv[1] << std::endl;
  }
  return EXIT_SUCCESS;
}
