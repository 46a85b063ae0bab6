/*---------------------------------------------------------------------------*\
    stirtank-orchestrator: CFD-DEM for solid-liquid stirred tanks.
    License: GPL-3.0-or-later.

Class
    Foam::demExchange

Description
    The per-bead arrays the fluid and LIGGGHTS trade every coupling step,
    owned here and seen by the rest of the coupling only as points and
    vectors by tag: what is pulled (position, velocity, radius, and the spin
    only when a model or the spin coupling reads it) and what is pushed (the
    fluid force, Ksl and uf for LIGGGHTS' implicit drag, the torque).

    The arrays are LIGGGHTS' global per-tag blocks ([maxTag][width]); a
    pull fills them on every rank, a push is summed over ranks, so each rank
    writes the beads it holds and zeros elsewhere (clearPushed).

\*---------------------------------------------------------------------------*/

#ifndef demExchange_H
#define demExchange_H

#include "vector.H"
#include "point.H"
#include "label.H"
#include "liggghtsBridge.H"

namespace Foam
{

class demExchange
{
    stirtank::LiggghtsBridge& dem_;
    const bool pullsOmega_;
    const bool implicit_;
    const bool pushesTorque_;
    int size_;

    double** x_;
    double** v_;
    double** r_;
    double** omega_;
    double** force_;
    double** K_;
    double** uf_;
    double** torque_;

    static vector row(double* const* a, const label i)
    {
        return vector(a[i][0], a[i][1], a[i][2]);
    }

    static void setRow(double** a, const label i, const vector& w)
    {
        a[i][0] = w.x();
        a[i][1] = w.y();
        a[i][2] = w.z();
    }

public:

    demExchange
    (
        stirtank::LiggghtsBridge& dem,
        bool pullsOmega,
        bool implicitDrag,
        bool pushesTorque
    );

    ~demExchange();

    demExchange(const demExchange&) = delete;
    demExchange& operator=(const demExchange&) = delete;

    //- Pull every bead's state (arrays resized to LIGGGHTS' largest tag)
    void pull();

    //- Push this rank's forces (and torques) for the next coupling step
    void push() const;

    //- Zero what this rank pushes, before it writes the beads it holds
    void clearPushed();

    //- Length of every array: the largest tag
    label size() const { return size_; }

    // The bead with tag i + 1, as last pulled

        //- In the box (LIGGGHTS gives a radius of 0 to a missing tag)
        bool present(const label i) const { return r_[i][0] > 0; }
        //- Position and velocity are finite numbers
        bool finite(const label i) const
        {
            return finitePosition(i) && finiteVelocity(i);
        }
        bool finitePosition(const label i) const;
        bool finiteVelocity(const label i) const;
        point x(const label i) const { return row(x_, i); }
        vector v(const label i) const { return row(v_, i); }
        scalar radius(const label i) const { return r_[i][0]; }
        //- Zero unless pulled
        vector omega(const label i) const
        {
            return pullsOmega_ ? row(omega_, i) : vector::zero;
        }

    // What this rank pushes for the bead with tag i + 1

        void setForce(const label i, const vector& f) { setRow(force_, i, f); }
        //- LIGGGHTS' implicit drag: coefficient and fluid velocity
        void setImplicitDrag(const label i, const scalar K, const vector& uf)
        {
            K_[i][0] = K;
            setRow(uf_, i, uf);
        }
        void setTorque(const label i, const vector& T) { setRow(torque_, i, T); }
};

} // namespace Foam

#endif
