/// mimalloc keeps freed pages: glibc's allocator returned a replan's megabytes to the kernel
/// and faulted them back in on the next, a large share of a replan on the hood.
#[global_allocator]
static GLOBAL: mimalloc::MiMalloc = mimalloc::MiMalloc;

fn main() -> std::process::ExitCode {
    pathtune::process::no_transparent_huge_pages();
    pathtune::cli::main()
}
