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
#ifndef TSurfacesDicomSeries_h
#define TSurfacesDicomSeries_h

// An input that is a directory is a DICOM series (issue 18): ITK's GDCM series helper finds the series in it, the
// one asked for (`--series UID`) or the one with the most slices, with its files sorted by position along the
// slices' normal; ITK's series reader stacks them into a volume with the origin, spacing and direction of the
// DICOM tags.

#include "TSurfacesDicomModule.h"
#include "TSurfacesInputValidation.h"
#include "TSurfacesProgram.h"

#include "itkImage.h"
#include "itkImageSeriesReader.h"
#include "itkMetaDataObject.h"

#include <algorithm>
#include <cstdio>
#include <cctype>
#include <cstdint>
#include <filesystem>
#include <utility>
#include <stdexcept>
#include <string>
#include <vector>

namespace tsurfaces
{

/** The files of one DICOM series in `directory`, sorted by position: the series `uid`, or, without one, the series
 * with the most files. */
inline std::vector<std::string>
DicomSeriesFiles(const std::string & directory, const std::string & uid)
{
  const TSurfacesDicomSeriesList series = DicomSeriesOf(directory);
  if (series.empty())
  {
    throw std::runtime_error("the directory " + directory + " holds no DICOM series");
  }
  if (!uid.empty())
  {
    for (const auto & candidate : series)
    {
      if (candidate.first == uid)
      {
        return candidate.second;
      }
    }
    std::string known;
    for (const auto & candidate : series)
    {
      known +=
        (known.empty() ? "" : ", ") + candidate.first + " (" + std::to_string(candidate.second.size()) + " files)";
    }
    throw std::runtime_error("the directory " + directory + " holds no DICOM series " + uid + "; its series: " + known);
  }
  std::vector<std::string> largest;
  for (const auto & candidate : series)
  {
    if (candidate.second.size() > largest.size())
    {
      largest = candidate.second;
    }
  }
  return largest;
}

/** Walks the data elements of a DICOM Part 10 file (the bytes after the preamble and "DICM") and refuses one whose
 * declared length runs past the end of the file: GDCM allocates what a length says before it finds the file too
 * short (a flipped VR made it allocate 775 MB for 5 s; junk after the pixels, 1 GB; a file cut short hands over
 * missing pixels without an error; found by fuzz_image_inputs.py). The meta group is explicit VR little endian;
 * the rest follows its transfer syntax (a deflated data set is left to GDCM). Items and elements of undefined
 * length are entered, not skipped. */
inline void
CheckDicomElements(const std::vector<unsigned char> & bytes, const std::string & file)
{
  const auto damaged = [&file](const std::string & why) {
    return std::runtime_error("the DICOM file " + file + " is cut short or damaged: " + why);
  };
  const auto hex = [](unsigned int value) {
    char text[8];
    std::snprintf(text, sizeof(text), "%04X", value & 0xFFFFu);
    return std::string(text);
  };
  bool        meta = true, explicitVR = true, bigEndian = false;
  std::size_t position = 132;
  const auto  number = [&bytes, &bigEndian, &meta](std::size_t at, unsigned int size) {
    std::uint32_t value = 0;
    for (unsigned int k = 0; k < size; ++k)
    {
      const unsigned int shift = (bigEndian && !meta) ? 8 * (size - 1 - k) : 8 * k;
      value |= static_cast<std::uint32_t>(bytes[at + k]) << shift;
    }
    return value;
  };
  static const std::vector<std::string> longForms{ "OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                                   "SV", "UC", "UN", "UR", "UT", "UV" };
  std::string                           syntax;
  while (position < bytes.size())
  {
    if (position + 8 > bytes.size())
    {
      throw damaged("it ends inside the header of an element");
    }
    const unsigned int group = number(position, 2), element = number(position + 2, 2);
    if (meta && group != 0x0002)
    {
      meta = false;
      if (syntax == "1.2.840.10008.1.2.1.99")
      {
        return; // deflated: the data set is a zlib stream
      }
      explicitVR = syntax != "1.2.840.10008.1.2";
      bigEndian = syntax == "1.2.840.10008.1.2.2";
      continue; // the same element, read with the data set's syntax
    }
    const std::string tag = "(" + hex(group) + "," + hex(element) + ")";
    std::size_t       header = 8, length = 0;
    if (group == 0xFFFE || !explicitVR)
    {
      length = number(position + 4, 4); // items, delimiters and implicit VR: a 4-byte length
    }
    else
    {
      const std::string vr(bytes.begin() + position + 4, bytes.begin() + position + 6);
      if (std::isupper(static_cast<unsigned char>(vr[0])) == 0 || std::isupper(static_cast<unsigned char>(vr[1])) == 0)
      {
        throw damaged("its element " + tag + " has no value representation");
      }
      if (std::find(longForms.begin(), longForms.end(), vr) != longForms.end())
      {
        if (position + 12 > bytes.size())
        {
          throw damaged("it ends inside the header of element " + tag);
        }
        header = 12;
        length = number(position + 8, 4);
      }
      else
      {
        length = number(position + 6, 2);
      }
    }
    const bool itemOrDelimiter = group == 0xFFFE && element != 0xE000;
    if (length == 0xFFFFFFFFu || itemOrDelimiter)
    {
      position += header; // undefined length (a sequence, an item, encapsulated pixels): its contents follow
      continue;
    }
    if (position + header + length > bytes.size())
    {
      throw damaged("its element " + tag + " declares " + std::to_string(length) + " bytes where " +
                    std::to_string(bytes.size() - position - header) + " remain");
    }
    if (meta && element == 0x0010)
    {
      syntax.assign(bytes.begin() + position + header, bytes.begin() + position + header + length);
      while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' '))
      {
        syntax.pop_back();
      }
    }
    position += header + length;
  }
}

/** The checks of CheckDicomElements for every DICOM file of an INPUT directory (the files with the Part 10 "DICM"
 * mark; others are left to GDCM's series helper), before GDCM reads them. */
inline void
CheckDicomFilesInDirectory(const std::string & directory)
{
  std::error_code error;
  for (const auto & entry : std::filesystem::directory_iterator(directory, error))
  {
    if (!entry.is_regular_file(error))
    {
      continue;
    }
    const std::string                file = entry.path().string();
    const std::vector<unsigned char> bytes = ReadFileBytes(file);
    if (HasDicomMark(bytes))
    {
      CheckDicomElements(bytes, file);
    }
  }
}

/** Refuses a slice whose size differs from the first slice's: ITK's series reader would read it whole, beyond the
 * memory the first slice's size was checked against. */
inline void
CheckDicomSlicesAlike(const std::vector<std::string> & files)
{
  std::string firstSize;
  for (const auto & file : files)
  {
    auto io = NewDicomImageIO();
    io->SetFileName(file);
    io->ReadImageInformation();
    const std::string size = std::to_string(io->GetDimensions(0)) + " x " + std::to_string(io->GetDimensions(1)) +
                             " pixels of " + std::to_string(io->GetImageSizeInBytes()) + " bytes";
    firstSize = firstSize.empty() ? size : firstSize;
    if (size != firstSize)
    {
      throw std::runtime_error("the DICOM file " + file + " has " + size + ", the series' first slice " + firstSize);
    }
  }
}

/** The series reader of `TImage` over the files of the chosen series, with GDCM's image IO. */
template <typename TImage>
typename itk::ImageSeriesReader<TImage>::Pointer
DicomSeriesReader(const std::string & directory, const std::string & uid)
{
  auto reader = itk::ImageSeriesReader<TImage>::New();
  reader->SetImageIO(NewDicomImageIO());
  const std::vector<std::string> files = DicomSeriesFiles(directory, uid);
  CheckDicomSlicesAlike(files);
  reader->SetFileNames(files);
  return reader;
}

/** The shape of the chosen series, from its headers (ITK's series reader's output information: the first slice's
 * rows, columns and pixel spacing, the spacing between the first and last slices' positions). */
inline ImageShape
DicomSeriesShape(const std::string & directory, const std::string & uid)
{
  auto reader = DicomSeriesReader<itk::Image<float, 3>>(directory, uid);
  reader->UpdateOutputInformation();
  const auto   size = reader->GetOutput()->GetLargestPossibleRegion().GetSize();
  const auto   spacing = reader->GetOutput()->GetSpacing();
  ImageShape   shape;
  unsigned int dimension = 3;
  while (dimension > 2 && size[dimension - 1] == 1)
  {
    --dimension; // one slice: a 2D image
  }
  shape.dimension = dimension;
  shape.pixels = size[0] * size[1] * size[2];
  for (unsigned int axis = 0; axis < dimension; ++axis)
  {
    shape.size.push_back(size[axis]);
    shape.spacing.push_back(spacing[axis]);
  }
  return shape;
}

/** Refuses a series read into `image` whose slices are not evenly spaced (ITK's series reader records the largest
 * deviation from the spacing between the first and last slices): a slice is missing (a damaged file the series helper
 * skipped) or the spacing varies, and the volume's geometry would be wrong. */
template <typename TImage>
void
CheckDicomSeriesEvenlySpaced(const TImage & image, const std::string & directory)
{
  double deviation = 0.0;
  if (!itk::ExposeMetaData<double>(image.GetMetaDataDictionary(), "ITK_non_uniform_sampling_deviation", deviation))
  {
    return;
  }
  const double spacing = image.GetSpacing()[TImage::ImageDimension - 1];
  if (deviation > 0.01 * spacing)
  {
    throw std::runtime_error("the DICOM series in " + directory + " is not evenly spaced: its slices lie up to " +
                             std::to_string(deviation) + " away from a spacing of " + std::to_string(spacing) +
                             " (a slice is missing or damaged, or the spacing varies)");
  }
}

} // namespace tsurfaces

#endif
