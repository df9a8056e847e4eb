// Click a figure to see it at full size; click again (or press Escape) to close it.
document.addEventListener("DOMContentLoaded", () => {
  const close = () => document.querySelectorAll(".ayd-zoom").forEach((o) => o.remove());
  document.querySelectorAll(".cell_output img, figure img, img.ayd-zoomable").forEach((img) => {
    if (img.closest("a")) return; // a linked image keeps its link
    img.addEventListener("click", () => {
      const overlay = document.createElement("div");
      overlay.className = "ayd-zoom";
      const big = document.createElement("img");
      big.src = img.currentSrc || img.src;
      big.alt = img.alt;
      overlay.appendChild(big);
      overlay.addEventListener("click", close);
      document.body.appendChild(overlay);
    });
  });
  document.addEventListener("keydown", (e) => { if (e.key === "Escape") close(); });
});
