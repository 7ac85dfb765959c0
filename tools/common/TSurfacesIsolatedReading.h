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
#ifndef TSurfacesIsolatedReading_h
#define TSurfacesIsolatedReading_h

// ITK's image readers run in a child process (issue 20). The container checks of TSurfacesInputValidation.h refuse
// the damage known to take ITK 5.2's readers down, but a fuzzer keeps finding more inside MetaIO, NIfTI and libtiff
// (an abort(), a heap overwritten without a word). A reader that aborts, crashes or overwrites its heap in the
// child takes only the child down: the tool says one line and goes on with a heap no library has damaged. The child
// sends what it read (the header's shape, or the pixels and geometry) through a pipe.

#include "TSurfacesDicomSeries.h"
#include "TSurfacesProcessSetup.h"
#include "TSurfacesProgram.h"
#include "TSurfacesRawNifti.h"

#include "itkMacro.h"
#include "itkImage.h"
#include "itkImageFileReader.h"
#include "itkImageIOFactory.h"
#include "itkTSurfacesSystemInformation.h"

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#  include <csignal>
#  include <sys/wait.h>
#  include <unistd.h>
#  define TSURFACES_READS_IN_CHILD_PROCESS 1
#else
#  define TSURFACES_READS_IN_CHILD_PROCESS 0
#endif

#if defined(__has_feature)
#  if __has_feature(address_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#    define TSURFACES_HAS_SANITIZER 1
#  endif
#elif defined(__SANITIZE_ADDRESS__)
#  define TSURFACES_HAS_SANITIZER 1
#endif
#if defined(TSURFACES_HAS_SANITIZER)
extern "C" void
__sanitizer_set_death_callback(void (*callback)());
#endif

namespace tsurfaces
{

/** A reader that died in its child process, or ended without its whole answer (a failure like any other for the
 * tool; the fuzz target counts them by this type). */
struct ReaderCrashed : std::runtime_error
{
  using std::runtime_error::runtime_error;
};

/** The child's answer, written to the pipe: a first byte, then the result or the failure. */
enum class ChildAnswer : char
{
  Result = 'R',
  Failure = 'F',
  UsageFailure = 'U'
};

/** What the child sends: values of trivially copyable types and runs of bytes, as they are in memory (both ends
 * are the same program on the same machine). Without a descriptor (no fork), they go to a buffer. */
class PipeWriter
{
public:
  explicit PipeWriter(int descriptor) : m_Descriptor(descriptor) {}

  explicit PipeWriter(std::string & buffer) : m_Buffer(&buffer) {}

  void
  WriteBytes(const void * bytes, std::size_t count)
  {
    if (m_Buffer != nullptr)
    {
      m_Buffer->append(static_cast<const char *>(bytes), count);
      return;
    }
#if TSURFACES_READS_IN_CHILD_PROCESS
    const char * next = static_cast<const char *>(bytes);
    while (count > 0)
    {
      const ssize_t written = write(m_Descriptor, next, count);
      if (written < 0 && errno == EINTR)
      {
        continue;
      }
      if (written <= 0)
      {
        throw std::runtime_error("the pipe to the reading process closed");
      }
      next += written;
      count -= static_cast<std::size_t>(written);
    }
#else
    (void)bytes;
    (void)count;
#endif
  }

  template <typename T>
  void
  Write(const T & value)
  {
    static_assert(std::is_trivially_copyable<T>::value, "only plain values go through the pipe");
    WriteBytes(&value, sizeof(T));
  }

  void
  WriteText(const std::string & text)
  {
    Write(text.size());
    WriteBytes(text.data(), text.size());
  }

private:
  int           m_Descriptor{ -1 };
  std::string * m_Buffer{ nullptr };
};

/** The receiving side of PipeWriter; a pipe (or buffer) that ends before what is asked throws PipeEndedEarly. */
class PipeReader
{
public:
  struct PipeEndedEarly
  {};

  explicit PipeReader(int descriptor) : m_Descriptor(descriptor) {}

  explicit PipeReader(const std::string & buffer) : m_Buffer(&buffer) {}

  void
  ReadBytes(void * bytes, std::size_t count)
  {
    if (m_Buffer != nullptr)
    {
      if (count > m_Buffer->size() - m_Offset)
      {
        throw PipeEndedEarly{};
      }
      std::memcpy(bytes, m_Buffer->data() + m_Offset, count);
      m_Offset += count;
      return;
    }
#if TSURFACES_READS_IN_CHILD_PROCESS
    char * next = static_cast<char *>(bytes);
    while (count > 0)
    {
      const ssize_t received = read(m_Descriptor, next, count);
      if (received < 0 && errno == EINTR)
      {
        continue;
      }
      if (received <= 0)
      {
        throw PipeEndedEarly{};
      }
      next += received;
      count -= static_cast<std::size_t>(received);
    }
#else
    (void)bytes;
    (void)count;
    throw PipeEndedEarly{};
#endif
  }

  template <typename T>
  T
  Read()
  {
    static_assert(std::is_trivially_copyable<T>::value, "only plain values go through the pipe");
    T value;
    ReadBytes(&value, sizeof(T));
    return value;
  }

  /** A text of at most `limit` bytes (a longer length means the child wrote something else). */
  std::string
  ReadText(std::size_t limit = 1u << 20)
  {
    const auto size = Read<std::size_t>();
    if (size > limit)
    {
      throw PipeEndedEarly{};
    }
    std::string text(size, '\0');
    ReadBytes(&text[0], size);
    return text;
  }

private:
  int                 m_Descriptor{ -1 };
  const std::string * m_Buffer{ nullptr };
  std::size_t         m_Offset{ 0 };
};

/** How a child that did not answer ended, in words: "it was killed by SIGSEGV (segmentation fault)". */
inline std::string
DescribeChildEnd(int status)
{
#if TSURFACES_READS_IN_CHILD_PROCESS
  if (WIFSIGNALED(status))
  {
    const int    signal = WTERMSIG(status);
    const char * name = signal == SIGABRT   ? "SIGABRT"
                        : signal == SIGSEGV ? "SIGSEGV"
                        : signal == SIGBUS  ? "SIGBUS"
                        : signal == SIGFPE  ? "SIGFPE"
                        : signal == SIGILL  ? "SIGILL"
                        : signal == SIGKILL ? "SIGKILL"
                                            : nullptr;
    const char * description = strsignal(signal);
    return std::string("it was killed by ") + (name ? name : "signal " + std::to_string(signal)) + " (" +
           (description ? description : "unknown signal") + ")";
  }
  if (WIFEXITED(status))
  {
    return "it exited with status " + std::to_string(WEXITSTATUS(status)) + " without an answer";
  }
#else
  (void)status;
#endif
  return "it ended without an answer";
}

#if TSURFACES_READS_IN_CHILD_PROCESS
/** In the child: the signals the tool handles (interrupt cleanup) and the crash handlers a fuzzer or a sanitizer
 * installs go back to their defaults, so that a crash ends the child, and only the child, at once. */
inline void
ResetSignalsInChild()
{
  for (const int signal : { SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL })
  {
    std::signal(signal, SIG_DFL);
  }
#  if defined(TSURFACES_HAS_SANITIZER)
  __sanitizer_set_death_callback(nullptr);
#  endif
}

/** In the child: computes the result, sends ChildAnswer::Result and the result (or the failure), and ends the
 * process without running the parent's exit handlers or flushing its buffers. */
template <typename TCompute, typename TSend>
[[noreturn]] void
AnswerInChild(int descriptor, TCompute && compute, TSend && send)
{
  ResetSignalsInChild();
  PipeWriter writer(descriptor);
  int        status = 0;
  try
  {
    const auto result = compute();
    writer.Write(ChildAnswer::Result);
    send(writer, result);
  }
  catch (const UsageError & error)
  {
    writer.Write(ChildAnswer::UsageFailure);
    writer.WriteText(error.what());
  }
  catch (const itk::ExceptionObject & error)
  {
    writer.Write(ChildAnswer::Failure);
    writer.WriteText(WithoutItkPrefix(error.GetDescription()));
  }
  catch (const std::exception & error)
  {
    writer.Write(ChildAnswer::Failure);
    writer.WriteText(error.what());
  }
  catch (...)
  {
    status = 3;
  }
  std::fflush(stderr);
  _exit(status);
}

/** Waits for the child, through interruptions; its wait status. */
inline int
WaitForChild(pid_t child)
{
  int status = 0;
  while (waitpid(child, &status, 0) < 0 && errno == EINTR)
  {}
  return status;
}
#endif

/** `compute()` (which reads `path`) run in a child process: the child sends its result with `send(writer, result)`
 * and this process reads it back with `receive(reader)`. A child that throws makes this throw the same message (a
 * UsageError stays one); a child that dies, or ends without its whole answer, makes it throw "the reader of `path`
 * crashed on it (...)". Without fork (not a POSIX system), all three run in this process, through a buffer. */
template <typename TCompute, typename TSend, typename TReceive>
auto
RunInChildProcess(const std::string & path, TCompute && compute, TSend && send, TReceive && receive)
  -> decltype(receive(std::declval<PipeReader &>()))
{
#if TSURFACES_READS_IN_CHILD_PROCESS
  int ends[2];
  if (pipe(ends) != 0)
  {
    throw std::runtime_error("cannot read " + path + ": no pipe to a reading process (" + std::strerror(errno) + ")");
  }
  std::fflush(nullptr);
  StartHeapTopOnLargePage();
  const pid_t child = fork();
  if (child < 0)
  {
    close(ends[0]);
    close(ends[1]);
    throw std::runtime_error("cannot read " + path + ": no reading process (" + std::strerror(errno) + ")");
  }
  if (child == 0)
  {
    close(ends[0]);
    AnswerInChild(ends[1], compute, send);
  }
  close(ends[1]);
  PrefaultWhileChildWorks(ends[0]);
  PipeReader reader(ends[0]);
  struct CloseAndWait
  {
    int   descriptor;
    pid_t child;
    int   status{ 0 };
    bool  done{ false };
    int
    Finish()
    {
      if (!done)
      {
        // Closed first: a child still writing gets SIGPIPE instead of waiting for a reader that is gone.
        close(descriptor);
        status = WaitForChild(child);
        done = true;
      }
      return status;
    }
    ~CloseAndWait() { Finish(); }
  } ending{ ends[0], child };
  const auto crashed = [&path, &ending] {
    return ReaderCrashed("the reader of " + path + " crashed on it (" + DescribeChildEnd(ending.Finish()) +
                         "): the file is damaged or of a kind ITK cannot read");
  };
  try
  {
    const auto answer = reader.Read<ChildAnswer>();
    if (answer == ChildAnswer::Failure || answer == ChildAnswer::UsageFailure)
    {
      const std::string message = reader.ReadText();
      ending.Finish();
      if (answer == ChildAnswer::UsageFailure)
      {
        throw UsageError(message);
      }
      throw std::runtime_error(message);
    }
    if (answer != ChildAnswer::Result)
    {
      throw crashed();
    }
    auto      result = receive(reader);
    const int status = ending.Finish();
    RejoinHugePagesAfterChild();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    {
      throw crashed();
    }
    return result;
  }
  catch (const PipeReader::PipeEndedEarly &)
  {
    throw crashed();
  }
#else
  (void)path;
  std::string buffer;
  PipeWriter writer(buffer);
  send(writer, compute());
  PipeReader reader(buffer);
  return receive(reader);
#endif
}

/** Sends an image's largest region, origin, spacing and direction through the pipe (ReadGeometry reads them). */
template <unsigned int VDimension>
void
WriteGeometry(PipeWriter & writer, const itk::ImageBase<VDimension> & image)
{
  const auto region = image.GetLargestPossibleRegion();
  for (unsigned int axis = 0; axis < VDimension; ++axis)
  {
    writer.Write<long long>(region.GetIndex(axis));
    writer.Write<unsigned long long>(region.GetSize(axis));
    writer.Write<double>(image.GetOrigin()[axis]);
    writer.Write<double>(image.GetSpacing()[axis]);
    for (unsigned int column = 0; column < VDimension; ++column)
    {
      writer.Write<double>(image.GetDirection()(axis, column));
    }
  }
}

/** Sends an image's geometry and pixels (a plain pixel type) through the pipe. */
template <typename TImage>
void
WriteImage(PipeWriter & writer, const TImage & image)
{
  using PixelType = typename TImage::PixelType;
  static_assert(std::is_trivially_copyable<PixelType>::value, "only plain pixels go through the pipe");
  WriteGeometry<TImage::ImageDimension>(writer, image);
  writer.WriteBytes(image.GetBufferPointer(), image.GetLargestPossibleRegion().GetNumberOfPixels() * sizeof(PixelType));
}

/** What follows in the pipe while an image goes through it in slabs. */
enum class SlabMarker : std::uint8_t
{
  Slab,
  Failure,
  End
};

/** The image of `path` read with pixels of type TPixel and sent as WriteImage sends its geometry, a slab along the last
 * axis at a time (about 16 MB each): where ITK's IO streams (uncompressed NIfTI, MetaImage, NRRD...) the reading
 * process never holds the whole image, which at 1024^3 cost it 6 s of page faults; where it does not, the slabs are cut
 * from the whole image it read. */
template <typename TPixel, unsigned int VDimension>
void
WriteImageInSlabs(PipeWriter & writer, const std::string & path)
{
  using ImageType = itk::Image<TPixel, VDimension>;
  auto reader = itk::ImageFileReader<ImageType>::New();
  reader->SetFileName(path);
  reader->UpdateOutputInformation();
  ImageType * image = reader->GetOutput();
  const auto  largest = image->GetLargestPossibleRegion();
  WriteGeometry<VDimension>(writer, *image);
  constexpr unsigned int last = VDimension - 1;
  const std::size_t      sliceBytes = largest.GetNumberOfPixels() / largest.GetSize(last) * sizeof(TPixel);
  const auto             slices = static_cast<itk::SizeValueType>(
    std::max<std::size_t>(1, (std::size_t{ 16 } << 20) / std::max<std::size_t>(sliceBytes, 1)));
  // ITK's NIfTI reader streams a region row by row (a seek and a read each): for an image that fits the heap the
  // whole read is faster (512^3 bytes: 0.22 s against 0.8 s), and the slabs are then cut from it.
  const bool streamed = largest.GetNumberOfPixels() * sizeof(TPixel) >= (std::size_t{ 512 } << 20);
  // Reads `region`; on the reader's failure sends Failure and its message and answers false.
  const auto readRegion = [&writer, image](const typename ImageType::RegionType & region) {
    try
    {
      image->SetRequestedRegion(region);
      image->Update();
      return true;
    }
    catch (const itk::ExceptionObject & error)
    {
      writer.Write(SlabMarker::Failure);
      writer.WriteText(WithoutItkPrefix(error.GetDescription()));
      return false;
    }
  };
  if (!streamed && !readRegion(largest))
  {
    return;
  }
  // Each slab follows a marker: Slab and its byte count, or Failure and the reader's message (a file damaged past
  // its header fails here, after the answer began); End after the last.
  for (itk::SizeValueType first = 0; first < largest.GetSize(last); first += slices)
  {
    auto slab = largest;
    slab.SetIndex(last, largest.GetIndex(last) + static_cast<itk::IndexValueType>(first));
    slab.SetSize(last, std::min(slices, largest.GetSize(last) - first));
    if (!readRegion(slab))
    {
      return;
    }
    // The slab spans every lower axis whole, so it is contiguous in whatever region the reader buffered.
    const std::size_t bytes = slab.GetNumberOfPixels() * sizeof(TPixel);
    writer.Write(SlabMarker::Slab);
    writer.Write<unsigned long long>(bytes);
    writer.WriteBytes(image->GetBufferPointer() + image->ComputeOffset(slab.GetIndex()), bytes);
  }
  writer.Write(SlabMarker::End);
}

/** An image with the geometry WriteImage sent, allocated, its pixels not yet read. */
template <typename TImage>
typename TImage::Pointer
ReadGeometry(PipeReader & reader)
{
  constexpr unsigned int         D = TImage::ImageDimension;
  typename TImage::RegionType    region;
  typename TImage::PointType     origin;
  typename TImage::SpacingType   spacing;
  typename TImage::DirectionType direction;
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    region.SetIndex(axis, static_cast<typename TImage::IndexValueType>(reader.Read<long long>()));
    region.SetSize(axis, static_cast<typename TImage::SizeValueType>(reader.Read<unsigned long long>()));
    origin[axis] = reader.Read<double>();
    spacing[axis] = reader.Read<double>();
    for (unsigned int column = 0; column < D; ++column)
    {
      direction(axis, column) = reader.Read<double>();
    }
  }
  double pixels = 1.0;
  for (unsigned int axis = 0; axis < D; ++axis)
  {
    pixels *= static_cast<double>(region.GetSize(axis));
  }
  if (pixels > 1e13)
  {
    throw PipeReader::PipeEndedEarly{}; // no reader made this: a child whose memory was damaged
  }
  auto image = TImage::New();
  image->SetOrigin(origin);
  image->SetSpacing(spacing);
  image->SetDirection(direction);
  image->SetRegions(region);
  image->Allocate();
  itk::TSurfacesSystemInformation::PreferLargePages(image->GetBufferPointer(),
                                                    region.GetNumberOfPixels() * sizeof(typename TImage::PixelType));
  return image;
}

/** The image WriteImage sent, its pixels read straight into its buffer. */
template <typename TImage>
typename TImage::Pointer
ReadImage(PipeReader & reader)
{
  auto image = ReadGeometry<TImage>(reader);
  reader.ReadBytes(image->GetBufferPointer(),
                   image->GetLargestPossibleRegion().GetNumberOfPixels() * sizeof(typename TImage::PixelType));
  return image;
}

/** The image WriteImageInSlabs sent with pixels of type TFilePixel, each converted to TImage's pixel type as ITK's
 * reader converts it (a static_cast), a block at a time; the reader's failure on a slab is thrown as its message. */
template <typename TImage, typename TFilePixel>
typename TImage::Pointer
ReadWidenedImage(PipeReader & reader)
{
  auto                    image = ReadGeometry<TImage>(reader);
  auto *                  pixels = image->GetBufferPointer();
  const std::size_t       count = image->GetLargestPossibleRegion().GetNumberOfPixels();
  std::vector<TFilePixel> block(std::size_t{ 1 } << 18);
  std::size_t             done = 0;
  for (auto marker = reader.Read<SlabMarker>(); marker != SlabMarker::End; marker = reader.Read<SlabMarker>())
  {
    if (marker == SlabMarker::Failure)
    {
      throw std::runtime_error(reader.ReadText());
    }
    const auto bytes = reader.Read<unsigned long long>();
    if (marker != SlabMarker::Slab || bytes % sizeof(TFilePixel) != 0 || done + bytes / sizeof(TFilePixel) > count)
    {
      throw PipeReader::PipeEndedEarly{}; // no reader sent this: a child whose memory was damaged
    }
    for (std::size_t left = bytes / sizeof(TFilePixel); left > 0;)
    {
      const std::size_t length = std::min(block.size(), left);
      reader.ReadBytes(block.data(), length * sizeof(TFilePixel));
      for (std::size_t i = 0; i < length; ++i)
      {
        pixels[done + i] = static_cast<typename TImage::PixelType>(block[i]);
      }
      done += length;
      left -= length;
    }
  }
  if (done != count)
  {
    throw PipeReader::PipeEndedEarly{};
  }
  return image;
}

/** The integer pixel types of 8 and 16 bits, which a float holds exactly: read as they are in the child and sent
 * so, a quarter or half of the float bytes through the pipe (a 512^3 byte volume: 128 MB instead of 512 MB). */
enum class FilePixel : std::uint8_t
{
  AsRequested,
  UnsignedChar,
  SignedChar,
  UnsignedShort,
  Short
};

/** The FilePixel of the pixel type `TPixel`; AsRequested for a type that is none of them. */
template <typename TPixel>
constexpr FilePixel
FilePixelOf()
{
  return std::is_same<TPixel, unsigned char>::value    ? FilePixel::UnsignedChar
         : std::is_same<TPixel, signed char>::value    ? FilePixel::SignedChar
         : std::is_same<TPixel, unsigned short>::value ? FilePixel::UnsignedShort
         : std::is_same<TPixel, short>::value          ? FilePixel::Short
                                                       : FilePixel::AsRequested;
}

/** Which FilePixel `path` holds, for a scalar image of dimension `dimension` read into floats; AsRequested for any
 * other type. (ITK's NIfTI reader reports a file whose scl_slope and scl_inter rescale it as floats.) */
inline FilePixel
NarrowFilePixel(const std::string & path, unsigned int dimension)
{
  using IOComponent = itk::IOComponentEnum;
  auto io = itk::ImageIOFactory::CreateImageIO(path.c_str(), itk::ImageIOFactory::IOFileModeEnum::ReadMode);
  if (!io)
  {
    return FilePixel::AsRequested;
  }
  io->SetFileName(path);
  io->ReadImageInformation();
  if (io->GetNumberOfComponents() != 1 || io->GetNumberOfDimensions() != dimension)
  {
    return FilePixel::AsRequested;
  }
  switch (io->GetComponentType())
  {
    case IOComponent::UCHAR:
      return FilePixel::UnsignedChar;
    case IOComponent::CHAR:
      return FilePixel::SignedChar;
    case IOComponent::USHORT:
      return FilePixel::UnsignedShort;
    case IOComponent::SHORT:
      return FilePixel::Short;
    default:
      return FilePixel::AsRequested;
  }
}

/** Calls `action` with a value of the type `pixel` names (TRequested for AsRequested), and returns what it returns:
 * the one place that turns a FilePixel into a type. */
template <typename TRequested, typename TAction>
decltype(auto)
WithFilePixelType(FilePixel pixel, TAction && action)
{
  switch (pixel)
  {
    case FilePixel::UnsignedChar:
      return action(static_cast<unsigned char>(0));
    case FilePixel::SignedChar:
      return action(static_cast<signed char>(0));
    case FilePixel::UnsignedShort:
      return action(static_cast<unsigned short>(0));
    case FilePixel::Short:
      return action(static_cast<short>(0));
    case FilePixel::AsRequested:
      return action(TRequested{});
  }
  throw PipeReader::PipeEndedEarly{}; // no child sends another value: one whose memory was damaged
}

/** How the pixels reach the parent: through the pipe, or read by the parent straight from the file (a NIfTI file,
 * uncompressed or gzipped, whose bytes are the pixels, RawNiftiPixelOffset), after the child sent the offset and the
 * geometry. */
enum class PixelTransfer : std::uint8_t
{
  Pipe,
  File
};

/** An image read with ITK's reader for `TImage`, in a child process: the file `path`, or the DICOM series `series`
 * (the largest when empty) of the directory `path`. */
template <typename TImage>
typename TImage::Pointer
ReadImageInChildProcess(const std::string & path, const std::string & series = {})
{
  if (IsSeriesDirectory(path))
  {
    CheckDicomFilesInDirectory(path); // in this process: the checks are the tool's own code
  }
  constexpr unsigned int D = TImage::ImageDimension;
  using Pixel = typename TImage::PixelType;
  // The child's answer: the image as requested, or for floats the kind of pixel the file holds (FilePixel), which
  // is then read and sent slab by slab; or where the file's bytes are the pixels, their offset, with the requested
  // image holding only the geometry.
  struct Answer
  {
    FilePixel                    pixel{ FilePixel::AsRequested };
    std::optional<std::uint64_t> rawOffset{};
    typename TImage::Pointer     requested{};
  };
  return RunInChildProcess(
    path,
    [&path, &series] {
      Answer answer;
      if (IsSeriesDirectory(path))
      {
        auto reader = DicomSeriesReader<TImage>(path, series);
        reader->Update();
        CheckDicomSeriesEvenlySpaced(*reader->GetOutput(), path);
        answer.requested = reader->GetOutput();
        return answer;
      }
      RegisterDicomImageIOWhenNeeded(path, itk::ImageIOFactory::IOFileModeEnum::ReadMode);
      // Floats from any narrow integer file, and a narrow integer type from a file of that type, go slab by slab.
      answer.pixel = NarrowFilePixel(path, D);
      if (!std::is_same<Pixel, float>::value && answer.pixel != FilePixelOf<Pixel>())
      {
        answer.pixel = FilePixel::AsRequested;
      }
      auto reader = itk::ImageFileReader<TImage>::New();
      reader->SetFileName(path);
      reader->UpdateOutputInformation();
      const auto               extent = reader->GetOutput()->GetLargestPossibleRegion().GetSize();
      std::vector<std::size_t> size(extent.begin(), extent.end());
      answer.rawOffset = WithFilePixelType<Pixel>(
        answer.pixel, [&](auto stored) { return RawNiftiPixelOffset<decltype(stored)>(path, size); });
      if (!answer.rawOffset && IsCompressedNifti(path))
      {
        CheckCompressedNiftiPixels(path); // ITK's reader takes damaged or NaN pixels without a word
      }
      if (answer.rawOffset || answer.pixel == FilePixel::AsRequested)
      {
        if (!answer.rawOffset)
        {
          reader->Update();
        }
        answer.requested = reader->GetOutput();
      }
      return answer;
    },
    [&path](PipeWriter & writer, const Answer & answer) {
      writer.Write(answer.pixel);
      writer.Write(answer.rawOffset ? PixelTransfer::File : PixelTransfer::Pipe);
      if (answer.rawOffset)
      {
        writer.Write<unsigned long long>(*answer.rawOffset);
        WriteGeometry<D>(writer, *answer.requested);
      }
      else if (answer.pixel == FilePixel::AsRequested)
      {
        WriteImage(writer, *answer.requested);
      }
      else
      {
        WithFilePixelType<Pixel>(answer.pixel,
                                 [&](auto stored) { WriteImageInSlabs<decltype(stored), D>(writer, path); });
      }
    },
    [&path](PipeReader & reader) -> typename TImage::Pointer {
      const auto pixel = reader.Read<FilePixel>();
      if (reader.Read<PixelTransfer>() == PixelTransfer::File)
      {
        const auto offset = reader.Read<unsigned long long>();
        auto       image = ReadGeometry<TImage>(reader);
        WithFilePixelType<Pixel>(pixel, [&](auto stored) {
          ReadRawPixels<decltype(stored)>(
            path, offset, image->GetBufferPointer(), image->GetLargestPossibleRegion().GetNumberOfPixels());
        });
        return image;
      }
      if (pixel == FilePixel::AsRequested)
      {
        return ReadImage<TImage>(reader);
      }
      return WithFilePixelType<Pixel>(pixel,
                                      [&](auto stored) { return ReadWidenedImage<TImage, decltype(stored)>(reader); });
    });
}

/** ImageShapeOf(path) (ITK's ImageIO reading the header), or the shape of a directory's DICOM series, in a child
 * process. */
inline ImageShape
ImageShapeInChildProcess(const std::string & path, const std::string & series = {})
{
  if (IsSeriesDirectory(path))
  {
    CheckDicomFilesInDirectory(path);
  }
  return RunInChildProcess(
    path,
    [&path, &series] {
      if (IsSeriesDirectory(path))
      {
        return DicomSeriesShape(path, series);
      }
      RegisterDicomImageIOWhenNeeded(path, itk::ImageIOFactory::IOFileModeEnum::ReadMode);
      return ImageShapeOf(path);
    },
    [](PipeWriter & writer, const ImageShape & shape) {
      writer.Write(shape.dimension);
      writer.Write(shape.pixels);
      for (unsigned int axis = 0; axis < shape.dimension; ++axis)
      {
        writer.Write(shape.size[axis]);
        writer.Write(shape.spacing[axis]);
      }
      writer.Write(shape.pixelType);
    },
    [](PipeReader & reader) {
      ImageShape shape;
      shape.dimension = reader.Read<unsigned int>();
      shape.pixels = reader.Read<std::size_t>();
      if (shape.dimension > 16)
      {
        throw PipeReader::PipeEndedEarly{};
      }
      for (unsigned int axis = 0; axis < shape.dimension; ++axis)
      {
        shape.size.push_back(reader.Read<std::size_t>());
        shape.spacing.push_back(reader.Read<double>());
      }
      shape.pixelType = reader.Read<itk::IOComponentEnum>();
      return shape;
    });
}

} // namespace tsurfaces

#endif
