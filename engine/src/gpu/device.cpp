// Device: instance, validation messenger, physical-device choice, queue, memory allocation.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <utility>

#include "gpu/device.hpp"
#include "gpu/staging_ring.hpp"
#include "ossa/core/log.hpp"

#define GLFW_INCLUDE_NONE
#define GLFW_INCLUDE_VULKAN
#include <GLFW/glfw3.h>

namespace ossa::gpu {

std::string vkResultName(VkResult r) {
  switch (r) {
#define C(x) case x: return #x
    C(VK_SUCCESS); C(VK_NOT_READY); C(VK_TIMEOUT); C(VK_INCOMPLETE); C(VK_SUBOPTIMAL_KHR);
    C(VK_ERROR_OUT_OF_HOST_MEMORY); C(VK_ERROR_OUT_OF_DEVICE_MEMORY); C(VK_ERROR_INITIALIZATION_FAILED);
    C(VK_ERROR_DEVICE_LOST); C(VK_ERROR_MEMORY_MAP_FAILED); C(VK_ERROR_LAYER_NOT_PRESENT);
    C(VK_ERROR_EXTENSION_NOT_PRESENT); C(VK_ERROR_FEATURE_NOT_PRESENT); C(VK_ERROR_INCOMPATIBLE_DRIVER);
    C(VK_ERROR_TOO_MANY_OBJECTS); C(VK_ERROR_FORMAT_NOT_SUPPORTED); C(VK_ERROR_SURFACE_LOST_KHR);
    C(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR); C(VK_ERROR_OUT_OF_DATE_KHR);
#undef C
    default: return "VkResult(" + std::to_string(static_cast<int>(r)) + ")";
  }
}

InstanceOwner::~InstanceOwner() {
  if (instance == VK_NULL_HANDLE) return;
  if (surface != VK_NULL_HANDLE) vkDestroySurfaceKHR(instance, surface, nullptr);
  if (messenger != VK_NULL_HANDLE) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance, messenger, nullptr);
  }
  vkDestroyInstance(instance, nullptr);
}

DeviceOwner::~DeviceOwner() {
  if (device != VK_NULL_HANDLE) vkDestroyDevice(device, nullptr);
}

namespace {

VKAPI_ATTR VkBool32 VKAPI_CALL onLayerMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data,
                                                   void* user) {
  if (severity < VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT) return VK_FALSE;
  static_cast<Device*>(user)->onValidationMessage(severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT,
                                                  data && data->pMessage ? data->pMessage : "(no message)");
  return VK_FALSE;
}

bool hasLayer(const char* name) {
  std::uint32_t n = 0;
  vkEnumerateInstanceLayerProperties(&n, nullptr);
  std::vector<VkLayerProperties> layers(n);
  vkEnumerateInstanceLayerProperties(&n, layers.data());
  return std::any_of(layers.begin(), layers.end(), [&](const auto& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool hasInstanceExtension(const char* name) {
  std::uint32_t n = 0;
  vkEnumerateInstanceExtensionProperties(nullptr, &n, nullptr);
  std::vector<VkExtensionProperties> exts(n);
  vkEnumerateInstanceExtensionProperties(nullptr, &n, exts.data());
  return std::any_of(exts.begin(), exts.end(), [&](const auto& e) { return std::strcmp(e.extensionName, name) == 0; });
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

int deviceRank(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

}  // namespace

Device::~Device() {
  if (dev_.device != VK_NULL_HANDLE) vkDeviceWaitIdle(dev_.device);
}

Status Device::create(const GpuOptions& options) {
  OSSA_TRY(createInstance(options));
  OSSA_TRY(pickPhysical(options));
  OSSA_TRY(createLogical());
  memory_.init(*this);
  staging_ = std::make_unique<StagingRing>();
  return staging_->create(*this, StagingRing::kCapacity);
}

void Device::onValidationMessage(bool error, const char* message) {
  std::string msg = message;
  {
    std::lock_guard lock(stats_mutex_);
    if (error)
      ++stats_.errors;
    else
      ++stats_.warnings;
    if (stats_.messages.size() < 32) stats_.messages.push_back(msg);
  }
  log::warn("vulkan validation: " + msg);
}

ValidationStats Device::stats() const {
  std::lock_guard lock(stats_mutex_);
  return stats_;
}

void Device::waitIdle() {
  if (dev_.device == VK_NULL_HANDLE) return;
  if (staging_) (void)staging_->flush();  // a failed submit dropped its batch: nothing of it is pending
  vkDeviceWaitIdle(dev_.device);
  if (staging_) staging_->retire();
}

Status Device::createInstance(const GpuOptions& options) {
  const char* layer = "VK_LAYER_KHRONOS_validation";
  validation_ = options.validation && hasLayer(layer);
  if (options.require_validation && !validation_)
    return makeError(Errc::not_found, "the Vulkan validation layer VK_LAYER_KHRONOS_validation is not installed "
                                      "(Debian: vulkan-validationlayers)");
  debug_utils_ = hasInstanceExtension(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);

  std::vector<const char*> exts;
  if (debug_utils_) exts.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  if (options.window) {
    std::uint32_t n = 0;
    const char** glfw_exts = glfwGetRequiredInstanceExtensions(&n);
    if (!glfw_exts) return makeError(Errc::not_found, "GLFW found no Vulkan surface support for this display");
    exts.insert(exts.end(), glfw_exts, glfw_exts + n);
  }

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = options.app_name.c_str();
  app.pEngineName = "Ossa";
  app.apiVersion = VK_API_VERSION_1_1;

  VkDebugUtilsMessengerCreateInfoEXT dbg{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  dbg.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  dbg.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                    VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  dbg.pfnUserCallback = onLayerMessage;
  dbg.pUserData = this;

  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pApplicationInfo = &app;
  ci.enabledExtensionCount = static_cast<std::uint32_t>(exts.size());
  ci.ppEnabledExtensionNames = exts.data();
  if (validation_) {
    ci.enabledLayerCount = 1;
    ci.ppEnabledLayerNames = &layer;
    if (debug_utils_) ci.pNext = &dbg;
  }
  VkResult r = vkCreateInstance(&ci, nullptr, &inst_.instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED)
    return makeError(Errc::not_found, "no Vulkan driver found (" + vkResultName(r) +
                                          "); install mesa-vulkan-drivers for the lavapipe CPU device");
  OSSA_VK(r, "vkCreateInstance");
  if (validation_ && debug_utils_) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(inst_.instance, "vkCreateDebugUtilsMessengerEXT"));
    if (create) OSSA_VK(create(inst_.instance, &dbg, nullptr, &inst_.messenger), "vkCreateDebugUtilsMessengerEXT");
  }
  if (debug_utils_)
    set_name_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
        vkGetInstanceProcAddr(inst_.instance, "vkSetDebugUtilsObjectNameEXT"));
  if (options.window) OSSA_VK(glfwCreateWindowSurface(inst_.instance, options.window, nullptr, &inst_.surface),
                              "glfwCreateWindowSurface");
  return {};
}

Status Device::pickPhysical(const GpuOptions& options) {
  std::uint32_t n = 0;
  vkEnumeratePhysicalDevices(inst_.instance, &n, nullptr);
  if (n == 0) return makeError(Errc::not_found, "no Vulkan device (install mesa-vulkan-drivers for lavapipe)");
  std::vector<VkPhysicalDevice> devices(n);
  vkEnumeratePhysicalDevices(inst_.instance, &n, devices.data());

  const std::string& filter = options.device;  // the program passes $OSSA_DEVICE in, if it wants
  int best_rank = -1;
  std::string names;
  for (VkPhysicalDevice d : devices) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(d, &p);
    names += std::string(names.empty() ? "" : ", ") + p.deviceName;
    if (!filter.empty() && lower(p.deviceName).find(lower(filter)) == std::string::npos) continue;
    if (p.apiVersion < VK_API_VERSION_1_1) continue;
    std::uint32_t qn = 0;
    vkGetPhysicalDeviceQueueFamilyProperties(d, &qn, nullptr);
    std::vector<VkQueueFamilyProperties> qs(qn);
    vkGetPhysicalDeviceQueueFamilyProperties(d, &qn, qs.data());
    int family = -1;
    for (std::uint32_t i = 0; i < qn && family < 0; ++i) {
      if (!(qs[i].queueFlags & VK_QUEUE_GRAPHICS_BIT)) continue;
      if (inst_.surface) {
        VkBool32 present = VK_FALSE;
        vkGetPhysicalDeviceSurfaceSupportKHR(d, i, inst_.surface, &present);
        if (!present) continue;
      }
      family = static_cast<int>(i);
    }
    if (family < 0) continue;
    int rank = deviceRank(p.deviceType);
    if (rank > best_rank) {
      best_rank = rank;
      physical_ = d;
      props_ = p;
      queue_family_ = static_cast<std::uint32_t>(family);
    }
  }
  if (physical_ == VK_NULL_HANDLE) {
    if (!filter.empty())
      return makeError(Errc::not_found, "no Vulkan device matches '" + filter + "' (devices: " + names + ")");
    return makeError(Errc::not_found, "no Vulkan device with a graphics queue (devices: " + names + ")");
  }
  vkGetPhysicalDeviceMemoryProperties(physical_, &mem_props_);
  log::info(std::string("vulkan device: ") + props_.deviceName);
  return {};
}

Status Device::createLogical() {
  float priority = 1.0f;
  VkDeviceQueueCreateInfo q{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  q.queueFamilyIndex = queue_family_;
  q.queueCount = 1;
  q.pQueuePriorities = &priority;

  VkPhysicalDeviceFeatures supported{};
  vkGetPhysicalDeviceFeatures(physical_, &supported);
  VkPhysicalDeviceFeatures features{};
  vertex_stores_ = supported.vertexPipelineStoresAndAtomics == VK_TRUE;
  features.vertexPipelineStoresAndAtomics = supported.vertexPipelineStoresAndAtomics;
  features.largePoints = VK_FALSE;

  std::vector<const char*> exts;
  if (inst_.surface) exts.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);

  VkDeviceCreateInfo ci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  ci.queueCreateInfoCount = 1;
  ci.pQueueCreateInfos = &q;
  ci.pEnabledFeatures = &features;
  ci.enabledExtensionCount = static_cast<std::uint32_t>(exts.size());
  ci.ppEnabledExtensionNames = exts.data();
  OSSA_VK(vkCreateDevice(physical_, &ci, nullptr, &dev_.device), "vkCreateDevice");
  vkGetDeviceQueue(dev_.device, queue_family_, 0, &queue_);
  name(VK_OBJECT_TYPE_DEVICE, dev_.device, "ossa.device");
  name(VK_OBJECT_TYPE_QUEUE, queue_, "ossa.queue");

  VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
  pci.queueFamilyIndex = queue_family_;
  VkCommandPool pool;
  OSSA_VK(vkCreateCommandPool(dev_.device, &pci, nullptr, &pool), "vkCreateCommandPool");
  cmd_pool_ = Owned<VkCommandPool>(dev_.device, pool);
  name(VK_OBJECT_TYPE_COMMAND_POOL, pool, "ossa.command_pool");
  return {};
}

void Device::name(VkObjectType type, std::uint64_t handle, const std::string& n) const {
  if (!set_name_ || dev_.device == VK_NULL_HANDLE || handle == 0) return;
  VkDebugUtilsObjectNameInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  info.objectType = type;
  info.objectHandle = handle;
  info.pObjectName = n.c_str();
  set_name_(dev_.device, &info);
}

Result<std::uint32_t> Device::memoryType(std::uint32_t bits, VkMemoryPropertyFlags flags) const {
  for (std::uint32_t i = 0; i < mem_props_.memoryTypeCount; ++i)
    if ((bits & (1u << i)) && (mem_props_.memoryTypes[i].propertyFlags & flags) == flags) return i;
  return makeError(Errc::vulkan, "no Vulkan memory type with the required properties");
}

Result<Memory> Device::allocate(VkMemoryRequirements req, VkMemoryPropertyFlags flags, bool linear,
                                const std::string& debug_name) {
  auto type = memoryType(req.memoryTypeBits, flags);
  if (!type) return type.error();
  if (FaultInjection::fire(faults.allocations))
    return vkError(VK_ERROR_OUT_OF_DEVICE_MEMORY, "vkAllocateMemory for " + debug_name + " (injected failure)");
  return memory_.allocate(*type, req, linear, debug_name);
}

}  // namespace ossa::gpu
