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
#ifndef TSurfacesLibraryMessages_h
#define TSurfacesLibraryMessages_h

// What the libraries under ITK's readers print on stderr while a program reads its inputs (MetaIO's parse errors,
// NIfTI's "** ERROR", libtiff's warnings, ITK's own WARNING blocks, VNL's matrix dumps), captured (issue 20): a
// failure then says one line, its own, with the readers' words at its end as context, and a run that succeeds
// says them in one note line instead of a dozen lines of another program's format.

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#if defined(__unix__) || defined(__APPLE__)
#  include <unistd.h>
#endif

namespace tsurfaces
{

/** What one reader said: its file, and its distinct lines. */
struct LibraryWords
{
  std::string              path;
  std::vector<std::string> lines;

  std::string
  Text() const
  {
    std::string text = "the reader of " + path + " said: ";
    for (std::size_t i = 0; i < lines.size(); ++i)
    {
      text += (i > 0 ? "; " : "") + lines[i];
    }
    return text;
  }
};

/** The readers' words kept so far, one entry a file. */
inline std::vector<LibraryWords> &
LibraryMessages()
{
  static std::vector<LibraryWords> messages;
  return messages;
}

/** Adds the gist of `text`, captured while `path` was read, to what its reader said: at most three distinct lines
 * of at most 160 characters, without ITK's "WARNING: In FILE, line N" headers, its "Class (0x...): " prefixes, and
 * the rows of matrices. */
inline void
KeepLibraryText(const std::string & path, const std::string & text)
{
  auto & messages = LibraryMessages();
  auto   entry =
    std::find_if(messages.begin(), messages.end(), [&path](const LibraryWords & w) { return w.path == path; });
  std::vector<std::string> kept = entry == messages.end() ? std::vector<std::string>{} : entry->lines;
  std::size_t              start = 0;
  while (start < text.size() && kept.size() < 3)
  {
    std::size_t end = text.find('\n', start);
    end = end == std::string::npos ? text.size() : end;
    std::string line = text.substr(start, end - start);
    start = end + 1;
    line.erase(std::remove(line.begin(), line.end(), '\r'), line.end());
    const auto address = line.find(" (0x");
    const auto close = address == std::string::npos ? std::string::npos : line.find("): ", address);
    if (close != std::string::npos && close < 80)
    {
      line = line.substr(close + 3);
    }
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back())) != 0)
    {
      line.pop_back();
    }
    line = line.size() > 160 ? line.substr(0, 157) + "..." : line;
    const bool header = line.rfind("WARNING: In ", 0) == 0 || line.rfind("ERROR: In ", 0) == 0;
    const bool numbers = line.find_first_not_of(" 0123456789.-+e[]M=") == std::string::npos;
    if (line.empty() || header || numbers || std::find(kept.begin(), kept.end(), line) != kept.end())
    {
      continue;
    }
    kept.push_back(line);
  }
  if (kept.empty())
  {
    return;
  }
  if (entry == messages.end())
  {
    messages.push_back({ path, kept });
  }
  else
  {
    entry->lines = kept;
  }
}

/** While alive, what is written to the process's stderr (file descriptor 2) goes to a temporary file instead.
 * Only for reading, before the worker threads and the progress bar write anything. */
class CapturedStandardError
{
public:
  CapturedStandardError()
  {
#if defined(__unix__) || defined(__APPLE__)
    std::cerr.flush();
    std::fflush(stderr);
    m_File = std::tmpfile();
    m_Saved = m_File != nullptr ? dup(2) : -1;
    if (m_Saved < 0 || dup2(fileno(m_File), 2) < 0)
    {
      Close();
    }
#endif
  }
  CapturedStandardError(const CapturedStandardError &) = delete;
  CapturedStandardError &
  operator=(const CapturedStandardError &) = delete;
  ~CapturedStandardError() { Release(); }

  /** Puts stderr back and returns what was written to it meanwhile. */
  std::string
  Release()
  {
    std::string text;
#if defined(__unix__) || defined(__APPLE__)
    if (m_File == nullptr)
    {
      return text;
    }
    std::cerr.flush();
    std::fflush(stderr);
    if (m_Saved >= 0)
    {
      dup2(m_Saved, 2);
    }
    std::rewind(m_File);
    char buffer[4096];
    for (std::size_t read; text.size() < (1u << 20) && (read = std::fread(buffer, 1, sizeof(buffer), m_File)) > 0;)
    {
      text.append(buffer, read);
    }
    Close();
#endif
    return text;
  }

private:
  void
  Close()
  {
#if defined(__unix__) || defined(__APPLE__)
    if (m_Saved >= 0)
    {
      close(m_Saved);
    }
    if (m_File != nullptr)
    {
      std::fclose(m_File);
    }
#endif
    m_Saved = -1;
    m_File = nullptr;
  }

  std::FILE * m_File{ nullptr };
  int         m_Saved{ -1 };
};

/** Runs `read` (which reads `path`) with stderr captured; what the libraries said is kept in LibraryMessages(),
 * whether `read` returns or throws. */
template <typename TRead>
auto
ReadWithLibraryMessagesCaptured(const std::string & path, TRead && read) -> decltype(read())
{
  CapturedStandardError capture;
  struct Keep
  {
    CapturedStandardError & capture;
    const std::string &     path;
    ~Keep() { KeepLibraryText(path, capture.Release()); }
  } keep{ capture, path };
  return read();
}

/** `message` with the readers' words at its end, as context. */
inline std::string
WithLibraryContext(const std::string & message)
{
  std::string context;
  for (const auto & words : LibraryMessages())
  {
    context += (context.empty() ? "" : "; ") + words.Text();
  }
  return context.empty() ? message : message + " (" + context + ")";
}

} // namespace tsurfaces

#endif
