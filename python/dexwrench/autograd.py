"""The task energy as a PyTorch loss: ``task_energy(points, normals, energy)`` with
gradients to contact points and normals. CUDA tensors stay on the GPU (float32, passed
through ``__cuda_array_interface__``, no copies); CPU tensors run the float64 CPU path
(through numpy views). PyTorch is needed for this file only: ``import dexwrench`` works
without it.

    import torch, dexwrench as dw
    from dexwrench.autograd import task_energy
    E = dw.TaskEnergy(w=[0, 0, 0, 0, 0, 1], gamma_deg=15, mu=0.5, samples=100)
    p = torch.randn(8, 3, 3, device="cuda", requires_grad=True)  # (B, m, 3)
    loss = task_energy(p, n, E).sum(); loss.backward()           # p.grad
"""
import numpy as np
import torch


class TaskEnergyFunction(torch.autograd.Function):
    @staticmethod
    def forward(ctx, points, normals, energy):
        squeeze = points.dim() == 2
        p = points.unsqueeze(0) if squeeze else points
        n = normals.unsqueeze(0) if squeeze else normals
        need_grad = ctx.needs_input_grad[0] or ctx.needs_input_grad[1]
        if p.is_cuda:
            p = p.detach().to(torch.float32).contiguous()
            n = n.detach().to(torch.float32).contiguous()
            cost = torch.empty(p.shape[0], device=p.device, dtype=torch.float32)
            gp = torch.empty_like(p) if need_grad else None
            gn = torch.empty_like(n) if need_grad else None
            with torch.cuda.device(p.device):
                stream = torch.cuda.current_stream(p.device).cuda_stream
            energy.evaluate_device(p, n, cost, gp, gn, stream)
        else:
            pa = p.detach().to(torch.float64).contiguous().numpy()
            na = n.detach().to(torch.float64).contiguous().numpy()
            e, gpa, gna = energy.evaluate(pa, na, need_grad)
            cost = torch.from_numpy(np.asarray(e, dtype=np.float64))
            gp = torch.from_numpy(gpa) if need_grad else None
            gn = torch.from_numpy(gna) if need_grad else None
        cost = cost.to(points.dtype)
        if need_grad:
            ctx.save_for_backward(gp.to(points.dtype), gn.to(normals.dtype))
        ctx.squeeze = squeeze
        return cost[0] if squeeze else cost

    @staticmethod
    def backward(ctx, grad_cost):
        gp, gn = ctx.saved_tensors
        g = grad_cost.reshape(-1, 1, 1)
        dp, dn = g * gp, g * gn
        if ctx.squeeze:
            dp, dn = dp[0], dn[0]
        return dp, dn, None


def task_energy(points, normals, energy):
    """E_t of each case (B,) (or a scalar for (m, 3) inputs), differentiable in points and normals."""
    return TaskEnergyFunction.apply(points, normals, energy)
