/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::forceModels::Basset

Description
    Basset history force by van Hinsberg's window + tail method (thesis
    Eqs. 53-62, coefficients of its Appendix D):
        F = cB [ int_0^t g(tau)/sqrt(t - tau) dtau ],  cB = 3/2 dp^2 sqrt(pi rhoF muF)
        g = d/dt (u - v + dp^2/24 laplacian(u))
    The last N = 5 coupling steps (the window, t_win = 5 dt) are integrated
    with g piecewise linear (Eq. 55); older history goes into m = 10
    exponentials with time scales t_i = t~_i t_win, each updated by one
    recursion per step (Eqs. 58-62). The kernel fit holds to about 1e4
    t_win of history, to 0.1 %.

    Per particle a fixed 19 vectors (f of the last step, g_0..g_N+1, the
    10 tail integrals, the force), keyed by the LIGGGHTS atom id: every
    rank keeps the same table (the sampled f is summed over ranks), so a
    particle keeps its history when it changes rank; an id that is gone is
    dropped. Written beside the LIGGGHTS restart (DEM/restart/basset.<time>)
    at every checkpoint, read back when the solver starts from that time.

    A particle's history starts at its first coupling step with g = 0: the
    impulsive-start term g(t) H(0) of Eq. 22 is left out (particles are
    inserted at rest relative to a fluid sampled one step later). The
    coupling time step must stay fixed. The fluid takes the reaction in
    both VANS forms.

Usage
    In constant/couplingProperties (the case file writes it):

    forceModels         (Basset);

    No coefficients.

\*---------------------------------------------------------------------------*/

#ifndef Basset_H
#define Basset_H

#include "forceModel.H"
#include "Map.H"
#include "FixedList.H"

namespace Foam
{
namespace forceModels
{

class Basset
:
    public forceModel
{
public:

    //- Window steps and tail exponentials
    static const label nWindow = 5;
    static const label nTail = 10;

    //- State slots: f, g_0..g_N+1, tail integrals, force
    static const label slotG = 1;
    static const label slotTail = slotG + nWindow + 2;
    static const label slotForce = slotTail + nTail;
    static const label nSlots = slotForce + 1;

private:

    Map<List<vector>> history_;

    //- Step constants (the coupling step is fixed): window weights times
    //  sqrt(dt), and per tail term the weights of g_N, g_N+1 (over cB) and
    //  the decay exp(-dt/(2 t_i))
    FixedList<scalar, nWindow + 1> windowW_;
    FixedList<scalar, nTail> tailGN_;
    FixedList<scalar, nTail> tailGN1_;
    FixedList<scalar, nTail> tailDecay_;

    //- Advance one particle's state by one step with the new sample f
    void advance(List<vector>& h, const vector& f, const scalar cB) const;

    void readState(const fileName& file);

public:

    TypeName("Basset");

    Basset(const dictionary& coeffs, const couplingFields& fields);

    virtual void prepare() const
    {
        fields_.laplacianU();
    }

    virtual void update(const UList<particleSample>& held, const label maxTag);

    virtual vector force(const particleSample& s) const;

    virtual bool reactsOnFluid(const vansForm) const
    {
        return true;
    }

    virtual void writeState(const fileName& dir, const word& timeName) const;

    //- Particles with a history (all ranks alike)
    label size() const
    {
        return history_.size();
    }
};

} // namespace forceModels
} // namespace Foam

#endif
