// Large blocks on transparent huge pages where the kernel gives them only when asked
// (src/huge_pages.rs).
#[global_allocator]
static ALLOCATOR: vkray::huge_pages::HugePages = vkray::huge_pages::HugePages;

fn main() -> std::process::ExitCode {
    vkray::cli::main()
}
