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
#ifndef TSurfacesInputValidation_h
#define TSurfacesInputValidation_h

// Checks of an input image file made before ITK 5.2's readers see it (issue 20; docs/command-line.md, "What is
// checked before an image is read"). Some damage makes those readers end the process instead of throwing:
// - PNG: libpng's errors (a bad chunk CRC, a bad IHDR, a truncated or corrupt compressed stream, a bad row
//   filter) end in abort(), as ITK's PNG reader sets no recovery point;
// - JPEG: any error libjpeg raises while ITK probes the file (CanReadFile) crashes the process (SIGSEGV);
// - MetaImage: a negative NDims makes MetaIO's header parser loop forever, and a field name of 255 to 499
//   characters overflows its buffer (abort);
// - TIFF: a damaged image length or value count has libtiff allocate gigabytes for a small file;
// - NIfTI (.nii): a NaN in the orientation makes VNL abort() in the SVD ITK takes of it.
// Each check throws std::runtime_error with one line naming the file; a file that passes them is handed to ITK.

#include <cstdio> // before jpeglib.h, which uses FILE and size_t

#include <jpeglib.h>
#include <zlib.h>

#include <jerror.h> // after jpeglib.h: its message codes

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <csetjmp>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>
#if !defined(_WIN32)
#  include <unistd.h> // sysconf
#endif

namespace tsurfaces
{

/** The bytes of a file, at most `limit` of them; a file that cannot be opened yields nothing (ITK's own message
 * names it later). */
inline std::vector<unsigned char>
ReadFileBytes(const std::string & path, std::size_t limit = std::numeric_limits<std::size_t>::max())
{
  std::ifstream stream(path, std::ios::binary);
  if (!stream)
  {
    return {};
  }
  std::vector<unsigned char> bytes;
  char                       buffer[1 << 16];
  while (bytes.size() < limit && stream.read(buffer, sizeof(buffer)).gcount() > 0)
  {
    const auto count = std::min(static_cast<std::size_t>(stream.gcount()), limit - bytes.size());
    bytes.insert(bytes.end(), buffer, buffer + count);
  }
  return bytes;
}

/** The size of the file at `path` in bytes; 0 when it cannot be opened. */
inline std::size_t
FileSize(const std::string & path)
{
  std::ifstream stream(path, std::ios::binary | std::ios::ate);
  return stream ? static_cast<std::size_t>(std::max<std::streamoff>(0, stream.tellg())) : 0;
}

/** Refuses pixel data that end early: the readers of MetaImage and NIfTI-1 read what there is, say so on stderr
 * at most, and hand over an image whose last pixels are whatever the memory held. */
inline void
CheckPixelDataComplete(double available, double needed, const std::string & path, const std::string & format)
{
  if (available < needed)
  {
    std::ostringstream reason;
    reason << "its pixel data end after " << std::max(0.0, available) << " of the " << needed
           << " bytes its header asks for (the file is cut short)";
    throw std::runtime_error("the image " + path + " is a damaged " + format + " file: " + reason.str());
  }
}

/** A refusal: "the image PATH is a damaged FORMAT file: REASON". */
[[noreturn]] inline void
RefuseDamagedImage(const std::string & path, const std::string & format, const std::string & reason)
{
  throw std::runtime_error("the image " + path + " is a damaged " + format + " file: " + reason);
}

inline std::uint32_t
ReadBigEndian32(const unsigned char * bytes)
{
  return (std::uint32_t{ bytes[0] } << 24) | (std::uint32_t{ bytes[1] } << 16) | (std::uint32_t{ bytes[2] } << 8) |
         std::uint32_t{ bytes[3] };
}

/** What the PNG container check learns: the IHDR fields and the concatenated IDAT data. */
struct PngHeader
{
  std::uint32_t              width{ 0 };
  std::uint32_t              height{ 0 };
  unsigned int               bitDepth{ 0 };
  unsigned int               colourType{ 0 };
  bool                       interlaced{ false };
  std::vector<unsigned char> compressedData;
};

inline bool
HasPngSignature(const std::vector<unsigned char> & bytes)
{
  static const std::array<unsigned char, 8> signature{ 0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n' };
  return bytes.size() >= signature.size() && std::equal(signature.begin(), signature.end(), bytes.begin());
}

/** The IHDR fields as libpng accepts them (its default limits: at most 1,000,000 pixels a side). */
inline void
CheckPngImageHeader(const PngHeader & header, const std::string & path)
{
  const std::uint32_t largestSide = 1000000;
  if (header.width == 0 || header.height == 0 || header.width > largestSide || header.height > largestSide)
  {
    RefuseDamagedImage(path,
                       "PNG",
                       "IHDR gives " + std::to_string(header.width) + " x " + std::to_string(header.height) +
                         " pixels (each side must be 1 to 1000000)");
  }
  const unsigned int depth = header.bitDepth;
  bool               valid = false;
  switch (header.colourType)
  {
    case 0:
      valid = depth == 1 || depth == 2 || depth == 4 || depth == 8 || depth == 16;
      break;
    case 3:
      valid = depth == 1 || depth == 2 || depth == 4 || depth == 8;
      break;
    case 2:
    case 4:
    case 6:
      valid = depth == 8 || depth == 16;
      break;
    default:
      break;
  }
  if (!valid)
  {
    RefuseDamagedImage(path,
                       "PNG",
                       "IHDR gives colour type " + std::to_string(header.colourType) + " with bit depth " +
                         std::to_string(depth) + ", which PNG does not define");
  }
}

/** The chunk structure: the signature, IHDR first and valid, every chunk's length within the file and its CRC-32
 * right, only known critical chunks (IHDR, PLTE, IDAT, IEND) in their order, consecutive IDATs, IEND at the end.
 * Returns the header and the compressed image data. */
inline PngHeader
CheckPngChunks(const std::vector<unsigned char> & bytes, const std::string & path)
{
  if (!HasPngSignature(bytes))
  {
    RefuseDamagedImage(path, "PNG", "no PNG signature");
  }
  PngHeader   header;
  std::size_t position = 8;
  std::size_t chunkCount = 0;
  bool        sawPalette = false, sawData = false, dataEnded = false, sawEnd = false;
  while (!sawEnd)
  {
    if (bytes.size() - position < 12)
    {
      RefuseDamagedImage(path, "PNG", "it ends after " + std::to_string(bytes.size()) + " bytes, before IEND");
    }
    const std::uint32_t   length = ReadBigEndian32(&bytes[position]);
    const unsigned char * type = &bytes[position + 4];
    const std::string     name(reinterpret_cast<const char *>(type), 4);
    std::string           printable;
    for (const char c : name)
    {
      printable += (c >= 33 && c <= 126) ? std::string(1, c) : "?";
    }
    for (const unsigned char c : name)
    {
      if (!((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z')))
      {
        RefuseDamagedImage(
          path, "PNG", "chunk " + std::to_string(chunkCount + 1) + " has an invalid type '" + printable + "'");
      }
    }
    if (length > 0x7fffffffu || length > bytes.size() - position - 12)
    {
      RefuseDamagedImage(
        path, "PNG", "chunk " + printable + " claims " + std::to_string(length) + " bytes, beyond the end of the file");
    }
    const unsigned char * data = type + 4;
    const std::uint32_t   stored = ReadBigEndian32(data + length);
    const auto            computed = static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), type, 4 + length));
    if (stored != computed)
    {
      RefuseDamagedImage(path, "PNG", "chunk " + printable + " fails its CRC-32 check");
    }
    if (chunkCount == 0 && name != "IHDR")
    {
      RefuseDamagedImage(path, "PNG", "the first chunk is " + printable + ", not IHDR");
    }
    if (dataEnded && name == "IDAT")
    {
      RefuseDamagedImage(path, "PNG", "its IDAT chunks are not consecutive");
    }
    if (sawData && name != "IDAT")
    {
      dataEnded = true;
    }
    if (name == "IHDR")
    {
      if (chunkCount != 0 || length != 13)
      {
        RefuseDamagedImage(path, "PNG", chunkCount != 0 ? "a second IHDR chunk" : "IHDR is not 13 bytes long");
      }
      header.width = ReadBigEndian32(data);
      header.height = ReadBigEndian32(data + 4);
      header.bitDepth = data[8];
      header.colourType = data[9];
      if (data[10] != 0 || data[11] != 0 || data[12] > 1)
      {
        RefuseDamagedImage(path, "PNG", "IHDR gives an unknown compression, filter or interlace method");
      }
      header.interlaced = data[12] == 1;
      CheckPngImageHeader(header, path);
    }
    else if (name == "PLTE")
    {
      const std::uint32_t entries = length / 3;
      const std::uint32_t most = header.colourType == 3 ? (1u << header.bitDepth) : 256u;
      if (sawPalette || sawData || length % 3 != 0 || entries == 0 || entries > most || header.colourType == 0 ||
          header.colourType == 4)
      {
        RefuseDamagedImage(path, "PNG", "its PLTE chunk is misplaced or malformed");
      }
      sawPalette = true;
    }
    else if (name == "IDAT")
    {
      if (header.colourType == 3 && !sawPalette)
      {
        RefuseDamagedImage(path, "PNG", "a palette image without a PLTE chunk before its data");
      }
      sawData = true;
      header.compressedData.insert(header.compressedData.end(), data, data + length);
    }
    else if (name == "IEND")
    {
      sawEnd = true;
    }
    else if (name[0] >= 'A' && name[0] <= 'Z')
    {
      RefuseDamagedImage(path, "PNG", "unknown critical chunk " + printable);
    }
    position += 12 + std::size_t{ length };
    ++chunkCount;
  }
  if (!sawData)
  {
    RefuseDamagedImage(path, "PNG", "no IDAT chunk (no image data)");
  }
  return header;
}

/** The compressed image data: a complete zlib stream that inflates to exactly the bytes the header asks for (rows
 * of every interlace pass), each row starting with a filter type 0 to 4. */
inline void
CheckPngImageData(const PngHeader & header, const std::string & path)
{
  static const std::array<unsigned int, 4> channelsOfType{ 1, 0, 3, 1 }; // types 0, 2, 3 (4, 6 below)
  const unsigned int                       channels = header.colourType == 4   ? 2
                                                      : header.colourType == 6 ? 4
                                                                               : channelsOfType[header.colourType];
  // (rows, bytes per row including the filter byte) of each pass.
  std::vector<std::pair<std::uint64_t, std::uint64_t>> passes;
  const auto rowBytes = [&](std::uint64_t width) { return 1 + (width * channels * header.bitDepth + 7) / 8; };
  if (!header.interlaced)
  {
    passes.emplace_back(header.height, rowBytes(header.width));
  }
  else
  {
    static const std::array<unsigned int, 7> startX{ 0, 4, 0, 2, 0, 1, 0 }, stepX{ 8, 8, 4, 4, 2, 2, 1 };
    static const std::array<unsigned int, 7> startY{ 0, 0, 4, 0, 2, 0, 1 }, stepY{ 8, 8, 8, 4, 4, 2, 2 };
    for (unsigned int pass = 0; pass < 7; ++pass)
    {
      const std::uint64_t width =
        header.width > startX[pass] ? (header.width - startX[pass] + stepX[pass] - 1) / stepX[pass] : 0;
      const std::uint64_t height =
        header.height > startY[pass] ? (header.height - startY[pass] + stepY[pass] - 1) / stepY[pass] : 0;
      if (width > 0 && height > 0)
      {
        passes.emplace_back(height, rowBytes(width));
      }
    }
  }
  std::uint64_t expected = 0;
  for (const auto & pass : passes)
  {
    expected += pass.first * pass.second;
  }

  z_stream stream{};
  if (inflateInit(&stream) != Z_OK)
  {
    throw std::runtime_error("cannot check " + path + ": zlib failed to start");
  }
  stream.next_in = const_cast<Bytef *>(header.compressedData.data());
  stream.avail_in = static_cast<uInt>(header.compressedData.size());
  std::array<unsigned char, 65536> buffer;
  std::uint64_t                    produced = 0;
  std::size_t                      passIndex = 0;
  std::uint64_t                    rowInPass = 0, byteInRow = 0;
  int                              status = Z_OK;
  std::string                      problem;
  while (status == Z_OK)
  {
    stream.next_out = buffer.data();
    stream.avail_out = static_cast<uInt>(buffer.size());
    status = inflate(&stream, Z_NO_FLUSH);
    if (status != Z_OK && status != Z_STREAM_END)
    {
      problem = status == Z_BUF_ERROR ? "its compressed image data end too early"
                                      : std::string("its compressed image data are corrupt (zlib: ") +
                                          (stream.msg != nullptr ? stream.msg : "error") + ")";
      break;
    }
    const std::size_t count = buffer.size() - stream.avail_out;
    for (std::size_t i = 0; i < count && problem.empty(); ++i, ++produced)
    {
      if (passIndex >= passes.size())
      {
        problem = "its compressed image data hold more than the " + std::to_string(expected) + " bytes IHDR asks for";
        break;
      }
      if (byteInRow == 0 && buffer[i] > 4)
      {
        problem = "a row has the unknown filter type " + std::to_string(buffer[i]);
      }
      if (++byteInRow == passes[passIndex].second)
      {
        byteInRow = 0;
        if (++rowInPass == passes[passIndex].first)
        {
          rowInPass = 0;
          ++passIndex;
        }
      }
    }
    if (!problem.empty())
    {
      break;
    }
    if (status == Z_OK && stream.avail_in == 0 && stream.avail_out != 0)
    {
      problem = "its compressed image data end too early";
      break;
    }
  }
  inflateEnd(&stream);
  if (problem.empty() && produced != expected)
  {
    problem = "its image data hold " + std::to_string(produced) + " bytes, IHDR asks for " + std::to_string(expected);
  }
  if (!problem.empty())
  {
    RefuseDamagedImage(path, "PNG", problem);
  }
}

/** Refuses an image whose pixels, as floats, would not fit in this machine's memory (a damaged header's absurd
 * size would otherwise have the reader allocate and fill them for minutes). */
inline void
CheckImageFitsInMemory(std::size_t pixels, const std::string & path)
{
#if defined(_SC_PHYS_PAGES) && defined(_SC_PAGESIZE)
  const long pages = sysconf(_SC_PHYS_PAGES), pageSize = sysconf(_SC_PAGESIZE);
  if (pages > 0 && pageSize > 0 &&
      static_cast<double>(pixels) * sizeof(float) > static_cast<double>(pages) * static_cast<double>(pageSize))
  {
    throw std::runtime_error("the image " + path + " has " + std::to_string(pixels) +
                             " pixels: as floats they exceed this machine's memory");
  }
#else
  (void)pixels;
  (void)path;
#endif
}

/** libjpeg's errors, caught: the message is kept and control returns to the setjmp point. */
struct JpegErrorTrap
{
  jpeg_error_mgr manager{};
  std::jmp_buf   jump{};
  char           message[JMSG_LENGTH_MAX]{};
  bool           endedEarly{ false };
};

extern "C" inline void
TSurfacesJpegErrorExit(j_common_ptr info)
{
  auto * trap = reinterpret_cast<JpegErrorTrap *>(info->err);
  (*info->err->format_message)(info, trap->message);
  std::longjmp(trap->jump, 1);
}

/** libjpeg's warnings are not printed; the one that says the data ended early (libjpeg then fills the missing rows
 * with grey) is kept. */
extern "C" inline void
TSurfacesJpegQuietMessage(j_common_ptr info, int level)
{
  if (level < 0 && info->err->msg_code == JWRN_JPEG_EOF)
  {
    reinterpret_cast<JpegErrorTrap *>(info->err)->endedEarly = true;
  }
}

/** Decodes a JPEG completely with libjpeg (the library ITK's reader uses) under an error handler that returns,
 * and refuses the file when libjpeg raises an error anywhere (such a file would crash ITK 5.2's reader) or when its
 * data end early. */
inline void
CheckJpegDecodes(const std::vector<unsigned char> & bytes, const std::string & path)
{
  jpeg_decompress_struct info{};
  JpegErrorTrap          trap;
  info.err = jpeg_std_error(&trap.manager);
  trap.manager.error_exit = TSurfacesJpegErrorExit;
  trap.manager.emit_message = TSurfacesJpegQuietMessage;
  std::vector<JSAMPLE> row;
  if (setjmp(trap.jump) != 0)
  {
    jpeg_destroy_decompress(&info);
    std::string reason(trap.message);
    std::replace(reason.begin(), reason.end(), '\n', ' ');
    RefuseDamagedImage(path, "JPEG", reason + " (libjpeg)");
  }
  jpeg_create_decompress(&info);
  jpeg_mem_src(&info, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&info, TRUE);
  CheckImageFitsInMemory(std::size_t{ info.image_width } * info.image_height, path);
  jpeg_start_decompress(&info);
  row.resize(std::size_t{ info.output_width } * info.output_components);
  while (info.output_scanline < info.output_height)
  {
    JSAMPROW rows[1] = { row.data() };
    jpeg_read_scanlines(&info, rows, 1);
  }
  jpeg_finish_decompress(&info);
  jpeg_destroy_decompress(&info);
  if (trap.endedEarly)
  {
    RefuseDamagedImage(path, "JPEG", "its data end before its last row (the file is cut short)");
  }
}

/** TIFF's signature: "II" or "MM", then 42 (classic TIFF; BigTIFF, 43, is left to libtiff). */
inline bool
HasTiffSignature(const std::vector<unsigned char> & bytes)
{
  return bytes.size() >= 4 && ((bytes[0] == 'I' && bytes[1] == 'I' && bytes[2] == 42 && bytes[3] == 0) ||
                               (bytes[0] == 'M' && bytes[1] == 'M' && bytes[2] == 0 && bytes[3] == 42));
}

/** A classic TIFF's image file directories: each within the file, every entry whose values do not fit in the entry
 * (count x size of its type > 4 bytes) pointing at values that lie within the file, and each image's width x
 * length within the machine's memory as floats. libtiff allocates from those numbers before it reads anything: a
 * damaged length had it allocate 2.7 GB and spend 6 s on an 812-byte file (found by TSurfacesInputFilesFuzzer).
 * At most 64 directories are followed. */
inline void
CheckTiffDirectories(const std::vector<unsigned char> & bytes, const std::string & path)
{
  const bool little = bytes[0] == 'I';
  const auto number = [&bytes, little](std::size_t at, unsigned int width) {
    std::uint64_t value = 0;
    for (unsigned int k = 0; k < width; ++k)
    {
      value |= static_cast<std::uint64_t>(bytes[at + k]) << (8 * (little ? k : width - 1 - k));
    }
    return value;
  };
  // Bytes per value of the TIFF 6.0 field types 1 to 13; 0 for a type libtiff ignores.
  constexpr std::array<unsigned int, 14> typeSize{ 0, 1, 1, 2, 4, 8, 1, 1, 2, 4, 8, 4, 8, 4 };
  const std::uint64_t                    size = bytes.size();
  std::uint64_t                          directory = number(4, 4);
  for (unsigned int followed = 0; directory != 0 && followed < 64; ++followed)
  {
    if (directory + 2 > size)
    {
      RefuseDamagedImage(path, "TIFF", "a directory lies past the end of the file");
    }
    const std::uint64_t entries = number(static_cast<std::size_t>(directory), 2);
    if (directory + 2 + 12 * entries + 4 > size)
    {
      RefuseDamagedImage(
        path, "TIFF", "a directory of " + std::to_string(entries) + " entries runs past the end of the file");
    }
    std::uint64_t width = 0, length = 0;
    for (std::uint64_t e = 0; e < entries; ++e)
    {
      const auto          entry = static_cast<std::size_t>(directory + 2 + 12 * e);
      const auto          tag = static_cast<unsigned int>(number(entry, 2));
      const auto          type = static_cast<unsigned int>(number(entry + 2, 2));
      const std::uint64_t count = number(entry + 4, 4);
      if ((tag == 256 || tag == 257) && count == 1 && (type == 3 || type == 4))
      {
        (tag == 256 ? width : length) = number(entry + 8, type == 3 ? 2 : 4);
      }
      const std::uint64_t bytesOfValues = type < typeSize.size() ? count * typeSize[type] : 0;
      if (bytesOfValues > 4 && number(entry + 8, 4) + bytesOfValues > size)
      {
        RefuseDamagedImage(path,
                           "TIFF",
                           "tag " + std::to_string(number(entry, 2)) + " has " + std::to_string(count) +
                             " values, which do not lie within the file");
      }
    }
    // libtiff sizes its strip tables from the image's length before ITK can refuse its size.
    CheckImageFitsInMemory(
      static_cast<std::size_t>(std::min<double>(static_cast<double>(width) * static_cast<double>(length), 1e18)), path);
    directory = number(static_cast<std::size_t>(directory + 2 + 12 * entries), 4);
  }
}

/** The fields of a NIfTI-1 header (sizeof_hdr 348) in either byte order; `valid` is false for a short or another
 * header. */
struct NiftiHeaderFields
{
  const std::vector<unsigned char> & bytes;
  bool                               swapped{ false }; // the file's byte order is big-endian
  bool                               valid{ false };

  explicit NiftiHeaderFields(const std::vector<unsigned char> & header) : bytes(header)
  {
    if (bytes.size() >= 348)
    {
      swapped = Word(0) != 348;
      valid = Word(0) == 348;
    }
  }

  std::uint32_t
  Word(std::size_t at) const
  {
    std::uint32_t value = 0;
    for (unsigned int k = 0; k < 4; ++k)
    {
      value |= static_cast<std::uint32_t>(bytes[at + k]) << (8 * (swapped ? 3 - k : k));
    }
    return value;
  }

  std::int16_t
  Half(std::size_t at) const
  {
    return static_cast<std::int16_t>(swapped ? (bytes[at] << 8) | bytes[at + 1] : bytes[at] | (bytes[at + 1] << 8));
  }

  float
  Float(std::size_t at) const
  {
    const std::uint32_t bits = Word(at);
    float               value = 0.0f;
    std::memcpy(&value, &bits, sizeof(value));
    return value;
  }
};

/** Where a single-file NIfTI-1 header puts its pixels: the offset, the bytes and the datatype code, and whether the
 * file's byte order is big-endian; none for another header. */
struct NiftiPixelData
{
  std::uint64_t offset{ 352 };
  double        bytes{ 0.0 };
  int           datatype{ 0 };
  bool          swapped{ false };
};

inline std::optional<NiftiPixelData>
NiftiPixelDataOf(const NiftiHeaderFields & header)
{
  // dim[0..7] at 40, datatype at 70, bitpix at 72, vox_offset at 108, magic "n+1" (pixels in this file) at 344.
  if (!header.valid || header.bytes[344] != 'n' || header.bytes[345] != '+' || header.bytes[346] != '1' ||
      header.Half(40) < 1 || header.Half(40) > 7 || header.Half(72) <= 0)
  {
    return std::nullopt;
  }
  NiftiPixelData data;
  data.bytes = header.Half(72) / 8.0;
  for (int axis = 1; axis <= header.Half(40); ++axis)
  {
    data.bytes *= std::max<int>(1, header.Half(40 + 2 * axis));
  }
  const float offset = header.Float(108);
  data.offset = static_cast<std::uint64_t>(std::isfinite(offset) ? std::max(352.0f, offset) : 352.0f);
  data.datatype = header.Half(70);
  data.swapped = header.swapped;
  return data;
}

/** A NIfTI-1 header (sizeof_hdr 348, either byte order): its voxel sizes and orientation (pixdim, the quaternion
 * and its offsets, the three sform rows) must be finite. ITK 5.2's reader takes an SVD of the orientation, and VNL
 * calls abort() on a matrix with NaN elements (found by TSurfacesInputFilesFuzzer). Complex pixels are refused. With
 * `fileSize` (an uncompressed single-file .nii), the pixels after vox_offset must be all there. */
inline void
CheckNiftiHeader(const std::vector<unsigned char> & bytes, const std::string & path, std::size_t fileSize = 0)
{
  const NiftiHeaderFields header(bytes);
  if (!header.valid)
  {
    return; // ITK reports the short file, or it is not NIfTI-1
  }
  // pixdim[0..7] at 76, quatern_b/c/d and qoffset_x/y/z at 256, srow_x/y/z at 280: 8 + 6 + 12 floats.
  const std::array<std::pair<std::size_t, unsigned int>, 2> ranges{ { { 76, 8 }, { 256, 18 } } };
  for (const auto & [start, count] : ranges)
  {
    for (unsigned int k = 0; k < count; ++k)
    {
      if (!std::isfinite(header.Float(start + 4 * k)))
      {
        RefuseDamagedImage(path, "NIfTI", "its header holds a NaN or infinite voxel size or orientation");
      }
    }
  }
  // Complex pixels (NIFTI_TYPE_COMPLEX64, 128 and 256), which ITK reads as two components.
  const int datatype = header.Half(70);
  if (datatype == 32 || datatype == 1792 || datatype == 2048)
  {
    throw std::runtime_error("the image " + path +
                             " has complex pixels; tsurfaces segments scalar images (take their magnitude first)");
  }
  const std::optional<NiftiPixelData> pixels = NiftiPixelDataOf(header);
  if (fileSize == 0 || !pixels)
  {
    return; // the reader refuses a header it cannot use
  }
  CheckPixelDataComplete(
    static_cast<double>(fileSize) - static_cast<double>(pixels->offset), pixels->bytes, path, "NIfTI");
}

/** Whether the float32 (datatype 16) or float64 (64) pixels in `bytes` are all finite, in the file's byte order. */
inline bool
FloatPixelsAreFinite(const unsigned char * bytes, std::size_t count, int datatype, bool swapped)
{
  const std::size_t width = datatype == 16 ? 4 : 8;
  for (std::size_t at = 0; at + width <= count; at += width)
  {
    // The exponent's bits, all set for NaN and infinity, lie in the value's two most significant bytes.
    const unsigned char high = bytes[swapped ? at : at + width - 1];
    const unsigned char next = bytes[swapped ? at + 1 : at + width - 2];
    const bool          allSet =
      width == 4 ? (high & 0x7f) == 0x7f && (next & 0x80) == 0x80 : (high & 0x7f) == 0x7f && (next & 0xf0) == 0xf0;
    if (allSet)
    {
      return false;
    }
  }
  return true;
}

/** An open gzip stream, closed when it goes out of scope. */
struct GzipFile
{
  gzFile file{ nullptr };
  explicit GzipFile(const std::string & path) : file(gzopen(path.c_str(), "rb")) {}
  ~GzipFile()
  {
    if (file != nullptr)
    {
      gzclose(file);
    }
  }
  GzipFile(const GzipFile &) = delete;
  GzipFile &
  operator=(const GzipFile &) = delete;
};

/** Reads up to `count` bytes of `gzip` into `target` in pieces gzread can take; the bytes read, short at the
 * stream's end or at an error. */
inline std::size_t
ReadGzipBytes(gzFile gzip, void * target, std::size_t count)
{
  constexpr std::size_t piece = std::size_t{ 1 } << 30; // gzread takes an unsigned int and returns an int
  auto *                bytes = static_cast<unsigned char *>(target);
  std::size_t           done = 0;
  while (done < count)
  {
    const int got = gzread(gzip, bytes + done, static_cast<unsigned int>(std::min(piece, count - done)));
    if (got <= 0)
    {
      break;
    }
    done += static_cast<std::size_t>(got);
  }
  return done;
}

/** Refuses a gzip stream that ended at an error rather than after a whole stream: ITK 5.2's reader hands over a
 * stream cut short without a word, the missing pixels 0. */
inline void
CheckGzipStreamEnded(gzFile gzip, const std::string & path)
{
  int status = Z_OK;
  gzerror(gzip, &status);
  if (status != Z_OK)
  {
    RefuseDamagedImage(path, "NIfTI", "its compressed data end early or are damaged (the file is cut short)");
  }
}

/** Reads the rest of `gzip` to its end and refuses it unless it ends whole (a trailer cut short, a damaged block). */
inline void
CheckGzipStreamReadToItsEnd(gzFile gzip, const std::string & path)
{
  std::vector<unsigned char> rest(std::size_t{ 1 } << 16);
  while (ReadGzipBytes(gzip, rest.data(), rest.size()) == rest.size())
  {}
  CheckGzipStreamEnded(gzip, path);
}

/** The first 348 bytes of the stream `gzip` (a NIfTI-1 header's length), or none when it cannot be opened or is
 * shorter: ITK then says it cannot open or read the file. */
inline std::optional<std::vector<unsigned char>>
GzipNiftiHeaderBytes(const GzipFile & gzip)
{
  std::vector<unsigned char> header(348);
  if (gzip.file == nullptr || ReadGzipBytes(gzip.file, header.data(), header.size()) != header.size())
  {
    return std::nullopt;
  }
  return header;
}

/** The header of a gzip-compressed NIfTI-1 file (.nii.gz), read through zlib, gets CheckNiftiHeader's checks. Its
 * pixels are checked as they are read (CheckCompressedNiftiPixels, or the tool's own reading of them, ReadRawPixels),
 * so that the stream is decompressed once. */
inline void
CheckCompressedNiftiHeader(const std::string & path)
{
  const GzipFile gzip(path);
  if (const auto header = GzipNiftiHeaderBytes(gzip))
  {
    CheckNiftiHeader(*header, path);
  }
}

/** The pixels of a .nii.gz that ITK's reader will read: ITK 5.2's reader hands over a stream cut short without a word
 * (the missing pixels 0) and NaN pixels as 0, so the stream must end whole, after all the pixels, and float pixels
 * must be finite. */
inline void
CheckCompressedNiftiPixels(const std::string & path)
{
  const GzipFile gzip(path);
  const auto     header = GzipNiftiHeaderBytes(gzip);
  if (!header)
  {
    return;
  }
  const std::optional<NiftiPixelData> pixels = NiftiPixelDataOf(NiftiHeaderFields(*header));
  if (!pixels)
  {
    return;
  }
  const bool                 floats = pixels->datatype == 16 || pixels->datatype == 64;
  constexpr std::size_t      chunk = std::size_t{ 1 } << 20; // a multiple of every pixel's size: whole pixels
  std::vector<unsigned char> buffer(chunk);
  double                     skip = static_cast<double>(pixels->offset) - 348.0, pixelBytes = 0.0;
  bool                       finite = true;
  std::size_t                got = 0;
  while (skip > 0.0 &&
         (got = ReadGzipBytes(gzip.file, buffer.data(), static_cast<std::size_t>(std::min<double>(chunk, skip)))) > 0)
  {
    skip -= static_cast<double>(got);
  }
  while (skip <= 0.0 && (got = ReadGzipBytes(gzip.file, buffer.data(), chunk)) > 0)
  {
    const double wanted = std::max(0.0, std::min<double>(static_cast<double>(got), pixels->bytes - pixelBytes));
    if (floats && finite)
    {
      finite = FloatPixelsAreFinite(buffer.data(), static_cast<std::size_t>(wanted), pixels->datatype, pixels->swapped);
    }
    pixelBytes += wanted;
  }
  CheckGzipStreamEnded(gzip.file, path);
  CheckPixelDataComplete(pixelBytes, pixels->bytes, path, "NIfTI");
  if (!finite)
  {
    throw std::runtime_error("the image " + path + " has NaN or infinite pixels");
  }
}

/** MetaImage's field names, read as MetaIO's MET_Read reads them: a name runs from the first character that is not
 * white space to the first '=', ':' or line break (at most 500 characters, where MetaIO stops), trailing blanks
 * dropped; then MetaIO skips to the next '=' or ':' (across line breaks, so a name without one swallows the next
 * line's name) and reads the value to the end of its line; ElementDataFile ends the header. MetaIO copies a name it
 * does not know with strcpy into a buffer of 255 characters, so a name of 255 or more characters up to its first
 * NUL overflows it and glibc's check aborts the process. Found by TSurfacesInputFilesFuzzer: a misspelt field made
 * MetaIO take the pixels for header lines. */
inline void
CheckMetaImageFieldNames(const std::vector<unsigned char> & bytes, const std::string & path)
{
  constexpr std::size_t MetaIONameBuffer = 255, MetaIOLongestLine = 500;
  const std::size_t     end = bytes.size();
  const auto            separator = [](unsigned char c) { return c == '=' || c == ':'; };
  std::size_t           i = 0;
  while (i < end)
  {
    while (i < end && !separator(bytes[i]) && std::isspace(bytes[i]) != 0)
    {
      ++i;
    }
    const std::size_t nameStart = i;
    while (i < end && !separator(bytes[i]) && bytes[i] != '\r' && bytes[i] != '\n' && i - nameStart < MetaIOLongestLine)
    {
      ++i;
    }
    if (i >= end || i - nameStart >= MetaIOLongestLine)
    {
      return; // where MetaIO stops reading the header
    }
    std::string name(bytes.begin() + static_cast<std::ptrdiff_t>(nameStart),
                     bytes.begin() + static_cast<std::ptrdiff_t>(i));
    name = name.substr(0, name.find('\0')); // what strcpy copies
    while (!name.empty() && (name.back() == ' ' || name.back() == '\t'))
    {
      name.pop_back();
    }
    if (name.size() >= MetaIONameBuffer)
    {
      RefuseDamagedImage(path,
                         "MetaImage",
                         "its header has a field name of " + std::to_string(name.size()) +
                           " characters (MetaIO's limit is " + std::to_string(MetaIONameBuffer - 1) + ")");
    }
    if (name == "ElementDataFile")
    {
      return; // the pixels follow
    }
    while (i < end && !separator(bytes[i]))
    {
      ++i; // MetaIO's skip to the value
    }
    const std::size_t valueStart = i;
    while (i < end && bytes[i] != '\n')
    {
      ++i; // the value, to the end of its line
    }
    if (i - valueStart >= MetaIOLongestLine)
    {
      return; // a line longer than MetaIO's getline takes fails its stream
    }
    ++i;
  }
}

/** The bytes of one value of a MetaImage ElementType; 0 for a type this check leaves alone. */
inline double
MetaImageElementBytes(const std::string & type)
{
  static const std::array<std::pair<const char *, double>, 10> sizes{ { { "MET_CHAR", 1 },
                                                                        { "MET_UCHAR", 1 },
                                                                        { "MET_SHORT", 2 },
                                                                        { "MET_USHORT", 2 },
                                                                        { "MET_INT", 4 },
                                                                        { "MET_UINT", 4 },
                                                                        { "MET_LONG_LONG", 8 },
                                                                        { "MET_ULONG_LONG", 8 },
                                                                        { "MET_FLOAT", 4 },
                                                                        { "MET_DOUBLE", 8 } } };
  for (const auto & [name, bytes] : sizes)
  {
    if (type == name)
    {
      return bytes;
    }
  }
  return 0.0;
}

/** MetaImage's text header: NDims a whole number 1 to 10, DimSize as many whole positive numbers (MetaIO loops
 * forever on a negative NDims). Only a header with both fields is checked; MetaIO reports what is missing. The
 * uncompressed binary pixels of a .mha (ElementDataFile = LOCAL) must all be there. */
inline void
CheckMetaImageHeader(const std::vector<unsigned char> & bytes, const std::string & path)
{
  CheckMetaImageFieldNames(bytes, path);
  const std::size_t  headerEnd = std::min<std::size_t>(bytes.size(), 65536);
  std::istringstream lines(std::string(bytes.begin(), bytes.begin() + headerEnd));
  std::string        line;
  long long          dimensions = -1;
  double             pixels = 0.0, channels = 1.0, elementBytes = 0.0;
  bool               plainBinary = true, localData = false;
  std::streamoff     dataStart = 0;
  while (std::getline(lines, line))
  {
    const auto equals = line.find('=');
    if (equals == std::string::npos)
    {
      continue;
    }
    std::string key = line.substr(0, equals);
    key.erase(std::remove_if(key.begin(), key.end(), [](unsigned char c) { return std::isspace(c) != 0; }), key.end());
    std::istringstream value(line.substr(equals + 1));
    std::string        word;
    if (key == "NDims")
    {
      std::string extra;
      value >> word;
      char * end = nullptr;
      dimensions = std::strtoll(word.c_str(), &end, 10);
      if (word.empty() || *end != '\0' || dimensions < 1 || dimensions > 10 || (value >> extra))
      {
        RefuseDamagedImage(
          path, "MetaImage", "NDims is \"" + line.substr(equals + 1) + "\", not a whole number 1 to 10");
      }
    }
    else if (key == "DimSize" && dimensions > 0)
    {
      long long count = 0;
      pixels = 1.0;
      while (value >> word)
      {
        char *          end = nullptr;
        const long long size = std::strtoll(word.c_str(), &end, 10);
        if (*end != '\0' || size < 1 || size > 0x7fffffffLL)
        {
          RefuseDamagedImage(path, "MetaImage", "DimSize holds \"" + word + "\", not a whole number 1 to 2147483647");
        }
        pixels *= static_cast<double>(size);
        ++count;
      }
      if (count != dimensions)
      {
        RefuseDamagedImage(path,
                           "MetaImage",
                           "DimSize gives " + std::to_string(count) + " sizes for NDims " + std::to_string(dimensions));
      }
    }
    else if (key == "ElementType" && (value >> word))
    {
      elementBytes = MetaImageElementBytes(word);
    }
    else if (key == "ElementNumberOfChannels" && (value >> channels))
    {
      channels = std::max(1.0, channels);
    }
    else if ((key == "CompressedData" || key == "BinaryData") && (value >> word))
    {
      const bool yes = word == "True" || word == "true" || word == "1";
      plainBinary = plainBinary && (key == "CompressedData" ? !yes : yes);
    }
    else if (key == "HeaderSize")
    {
      plainBinary = false; // the pixels start elsewhere than after the header
    }
    else if (key == "ElementDataFile")
    {
      localData = (value >> word) && word == "LOCAL";
      dataStart = lines.tellg();
      break; // the data follow
    }
  }
  if (localData && plainBinary && pixels > 0.0 && elementBytes > 0.0 && dataStart > 0)
  {
    CheckPixelDataComplete(static_cast<double>(FileSize(path)) - static_cast<double>(dataStart),
                           pixels * channels * elementBytes,
                           path,
                           "MetaImage");
  }
}

inline bool
EndsWith(const std::string & text, const std::string & ending)
{
  if (text.size() < ending.size())
  {
    return false;
  }
  std::string tail = text.substr(text.size() - ending.size());
  std::transform(tail.begin(), tail.end(), tail.begin(), [](unsigned char c) { return std::tolower(c); });
  return tail == ending;
}

/** Every check that applies to the file at `path`, chosen by its content (PNG and JPEG signatures) or, for
 * MetaImage, its extension. Throws std::runtime_error (one line) when the file is refused. */
inline void
ValidateImageFile(const std::string & path)
{
  const bool metaImage = EndsWith(path, ".mha") || EndsWith(path, ".mhd");
  const bool jpegName = EndsWith(path, ".jpg") || EndsWith(path, ".jpeg");
  const bool nifti = EndsWith(path, ".nii");
  if (EndsWith(path, ".nii.gz"))
  {
    CheckCompressedNiftiHeader(path);
    return;
  }
  std::vector<unsigned char> bytes;
  {
    std::ifstream                probe(path, std::ios::binary);
    std::array<unsigned char, 8> start{};
    if (!probe || !probe.read(reinterpret_cast<char *>(start.data()), start.size()))
    {
      if (probe.is_open() && jpegName)
      {
        RefuseDamagedImage(path, "JPEG", "it is shorter than 8 bytes");
      }
      return; // missing or tiny: ITK's factory says it cannot open or read it
    }
    const bool png = HasPngSignature(std::vector<unsigned char>(start.begin(), start.end()));
    const bool jpeg = start[0] == 0xff && start[1] == 0xd8;
    const bool tiff = HasTiffSignature(std::vector<unsigned char>(start.begin(), start.end()));
    if (!png && !jpeg && !tiff && !metaImage && !jpegName && !nifti)
    {
      return;
    }
  }
  // A MetaImage's text header is all its check reads (a .mha holds its pixels after it).
  bytes = (metaImage || nifti) && !jpegName ? ReadFileBytes(path, 1 << 20) : ReadFileBytes(path);
  if (HasPngSignature(bytes))
  {
    CheckPngImageData(CheckPngChunks(bytes, path), path);
  }
  else if ((bytes.size() >= 2 && bytes[0] == 0xff && bytes[1] == 0xd8) || jpegName)
  {
    // A .jpg name is enough for ITK's JPEG reader to probe the file, so it is decoded whatever it starts with.
    CheckJpegDecodes(bytes, path);
  }
  else if (HasTiffSignature(bytes))
  {
    CheckTiffDirectories(bytes, path);
  }
  else if (metaImage)
  {
    CheckMetaImageHeader(bytes, path);
  }
  else if (nifti)
  {
    CheckNiftiHeader(bytes, path, FileSize(path));
  }
}

} // namespace tsurfaces

#endif
