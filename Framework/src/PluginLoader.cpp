#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "SearchPath.hpp"
#include "star/Plugin.hpp"

namespace star {

// One dlopen handle; closed when the last object made from it is gone.
class PluginLibrary {
 public:
  PluginLibrary(void* handle, std::string path, const StarPluginExport* exp)
      : handle_(handle), path_(std::move(path)), export_(exp) {}
  ~PluginLibrary() { dlclose(handle_); }
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  const std::string& path() const { return path_; }
  const StarPluginExport& descriptor() const { return *export_; }

 private:
  void* handle_;
  std::string path_;
  const StarPluginExport* export_;
};

namespace {

#if __SIZEOF_POINTER__ == 8
using Ehdr = Elf64_Ehdr;
using Phdr = Elf64_Phdr;
constexpr unsigned char kElfClass = ELFCLASS64;
#else
using Ehdr = Elf32_Ehdr;
using Phdr = Elf32_Phdr;
constexpr unsigned char kElfClass = ELFCLASS32;
#endif
#if __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
constexpr unsigned char kElfData = ELFDATA2LSB;
#else
constexpr unsigned char kElfData = ELFDATA2MSB;
#endif
#if defined(__x86_64__)
constexpr int kElfMachine = EM_X86_64;
#elif defined(__aarch64__)
constexpr int kElfMachine = EM_AARCH64;
#elif defined(__arm__)
constexpr int kElfMachine = EM_ARM;
#elif defined(__i386__)
constexpr int kElfMachine = EM_386;
#else
constexpr int kElfMachine = -1;  // not checked
#endif

bool readAt(int fd, void* out, size_t size, off_t offset) {
  return pread(fd, out, size, offset) == static_cast<ssize_t>(size);
}

// dlopen maps a library's segments as the program headers say, without comparing them with the
// file's size: a truncated file is mapped beyond its end, and the first access there raises
// SIGBUS inside dlopen, which kills the process. So the header and every segment are checked
// against the file first. Ok when the file looks loadable; otherwise why not.
Status checkElfFile(const std::string& path) {
  // O_NONBLOCK: a FIFO in a library's place is refused below, not waited on here.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return Status::Failure(std::string("cannot open it: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (fstat(fd, &st) != 0)
    return Status::Failure(std::string("cannot stat it: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) return Status::Failure("it is not a regular file");
  const auto fileSize = static_cast<uint64_t>(st.st_size);
  Ehdr h{};
  if (fileSize < sizeof h || !readAt(fd, &h, sizeof h, 0))
    return Status::Failure("it is " + std::to_string(fileSize) +
                           " bytes, shorter than an ELF header");
  if (std::memcmp(h.e_ident, ELFMAG, SELFMAG) != 0) return Status::Failure("it is not an ELF file");
  if (h.e_ident[EI_CLASS] != kElfClass)
    return Status::Failure(std::string("it is a ") +
                           (h.e_ident[EI_CLASS] == ELFCLASS32 ? "32" : "64") +
                           "-bit ELF file, or its header is corrupted");
  if (h.e_ident[EI_DATA] != kElfData)
    return Status::Failure("its byte order is not this machine's");
  if (h.e_type != ET_DYN)
    return Status::Failure("it is not a shared library (ELF type " + std::to_string(h.e_type) +
                           ")");
  if (kElfMachine >= 0 && h.e_machine != kElfMachine)
    return Status::Failure("it is built for another processor (ELF machine " +
                           std::to_string(h.e_machine) + ")");
  if (h.e_phentsize != sizeof(Phdr) || h.e_phnum == 0 || h.e_phnum == PN_XNUM)
    return Status::Failure("its program header table is corrupted");
  const uint64_t tableEnd = uint64_t(h.e_phoff) + uint64_t(h.e_phnum) * sizeof(Phdr);
  if (h.e_phoff == 0 || tableEnd > fileSize)
    return Status::Failure("its program header table lies beyond the end of the file (" +
                           std::to_string(fileSize) + " bytes): truncated?");
  // Not needed by dlopen, but at the file's end: where a cut-short copy shows first.
  if (h.e_shoff != 0 && uint64_t(h.e_shoff) + uint64_t(h.e_shnum) * h.e_shentsize > fileSize)
    return Status::Failure("its section header table lies beyond the end of the file (" +
                           std::to_string(fileSize) + " bytes): the file is truncated");
  std::vector<Phdr> segments(h.e_phnum);
  if (!readAt(fd, segments.data(), segments.size() * sizeof(Phdr), off_t(h.e_phoff)))
    return Status::Failure("its program header table cannot be read");
  bool loadable = false;
  for (const Phdr& p : segments) {
    if (p.p_type == PT_LOAD) {
      loadable = true;
      if (p.p_filesz > p.p_memsz)
        return Status::Failure("a loadable segment is larger in the file than in memory");
    }
    if (p.p_filesz == 0) continue;
    const uint64_t end = uint64_t(p.p_offset) + uint64_t(p.p_filesz);
    if (end < p.p_offset || end > fileSize)
      return Status::Failure("a segment ends at byte " + std::to_string(end) +
                             ", beyond the end of the file (" + std::to_string(fileSize) +
                             " bytes): the file is truncated or corrupted");
  }
  if (!loadable) return Status::Failure("it has no loadable segment");
  return Status::Ok();
}

}  // namespace

PluginLoader::PluginLoader(std::vector<std::string> searchPath)
    : searchPath_(std::move(searchPath)) {}

std::vector<std::string> PluginLoader::searchPathFromEnvironment() {
  return detail::searchPathFromEnvironment("STAR_PLUGIN_PATH");
}

Expected<std::shared_ptr<PluginLibrary>> PluginLoader::open(const std::string& name) {
  for (auto it = open_.begin(); it != open_.end();) {
    if (auto lib = it->second.lock()) {
      if (it->first == name) return lib;
      ++it;
    } else {
      it = open_.erase(it);
    }
  }
  if (name.empty() || name.find('/') != std::string::npos)
    return Status::Failure("plugin name '" + name + "' is not a plain library name");
  const std::string file = "lib" + name + ".so";
  std::string searched;
  for (const std::string& dir : searchPath_) {
    const std::string path = detail::joinPath(dir, file);
    searched += (searched.empty() ? "" : ", ") + path;
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) continue;
    if (const Status problem = checkElfFile(path); !problem)
      return problem.prefixed("plugin '" + name + "': refused " + path + " before loading it");
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* err = dlerror();
      return Status::Failure("plugin '" + name + "': cannot load " + path + ": " +
                             (err ? err : "unknown dlopen error"));
    }
    dlerror();
    auto* exp = static_cast<const StarPluginExport*>(dlsym(handle, "star_plugin_export"));
    if (!exp) {
      dlclose(handle);
      return Status::Failure("plugin '" + name + "': " + path +
                             " has no symbol 'star_plugin_export' (not a STAR plugin; export "
                             "it with STAR_EXPORT_PLUGIN)");
    }
    if (exp->abiVersion != kPluginAbiVersion) {
      const uint32_t abi = exp->abiVersion;
      dlclose(handle);
      return Status::Failure("plugin '" + name + "': " + path + " was built for plugin ABI " +
                             std::to_string(abi) + ", this runtime has ABI " +
                             std::to_string(kPluginAbiVersion) + "; rebuild the plugin");
    }
    auto lib = std::make_shared<PluginLibrary>(handle, path, exp);
    open_.emplace_back(name, lib);
    return lib;
  }
  return Status::Failure("plugin '" + name + "': " + file + " not found on STAR_PLUGIN_PATH (" +
                         (searched.empty() ? std::string("STAR_PLUGIN_PATH is empty; source "
                                                         "env-star.sh")
                                           : "searched " + searched) +
                         ")");
}

Expected<std::shared_ptr<void>> PluginLoader::createRaw(const std::string& name,
                                                        const std::string& interfaceName) {
  auto lib = open(name);
  if (!lib) return lib.status();
  const StarPluginExport& d = lib.value()->descriptor();
  if (interfaceName != d.interfaceName)
    return Status::Failure("plugin '" + name + "': " + lib.value()->path() + " implements '" +
                           d.interfaceName + "', but '" + interfaceName + "' is needed here");
  void* object = d.create();
  if (!object) return Status::Failure("plugin '" + name + "': its factory returned no object");
  // The deleter owns the library: it stays mapped while the object lives.
  std::shared_ptr<PluginLibrary> keep = lib.value();
  return std::shared_ptr<void>(object, [keep](void* p) { keep->descriptor().destroy(p); });
}

}  // namespace star
